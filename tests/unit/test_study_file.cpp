// The study results file's durability: rows come back from the journal when the HDF5 file is
// behind, a torn last journal record (a kill in mid-write) is dropped, and a file or journal
// of another study is refused, and so is one written by another build unless accepted; each
// configuration names the configuration whose packs it shares.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "core/build_id.hpp"
#include "core/error.hpp"
#include "io/hdf5_handle.hpp"
#include "io/study_file.hpp"
#include "study/study.hpp"

using namespace hopper;

namespace {

StudyDesc smoke(const std::string& extra = "") {
    return parse_study("scene: test_tiny_hopper.yaml\nreplicas: 4\n" + extra,
                       HOPPER_SOURCE_DIR "/input/study.yaml");
}

ReplicaResult row(int configuration, int64_t replica) {
    ReplicaResult r;
    r.configuration = configuration;
    r.replica = replica;
    r.avalanche_size = 10 + replica;
    return r;
}

TEST(StudyFile, JournalRowsSurviveATornRecordAndAStaleFile) {
    const std::string path = (std::filesystem::temp_directory_path() / "hopper_study_file_test.h5").string();
    const std::string journal = path + ".rank0.journal";
    std::filesystem::remove(path);
    std::filesystem::remove(journal);
    const StudyDesc st = smoke();
    {
        // a long rewrite interval: the HDF5 file keeps only the empty table, the rows live in
        // the journal, as after a kill between two rewrites
        StudyFile f(path, st, 0, true, 1e9);
        f.append(row(0, 0));
        f.append(row(0, 2));
    }
    {
        std::ofstream torn(journal, std::ios::binary | std::ios::app);
        torn << "half a record";  // a kill in the middle of the next write
    }
    StudyFile again(path, st, 0, true, 1e9);
    ASSERT_EQ(again.rows().size(), 2u);
    EXPECT_TRUE(again.done(0, 0));
    EXPECT_TRUE(again.done(0, 2));
    EXPECT_FALSE(again.done(0, 1));
    again.append(row(0, 1));
    again.finish();
    EXPECT_FALSE(std::filesystem::exists(journal)) << "finish() removes the journals";
    StudyFile final_file(path, st, 0, true);
    EXPECT_EQ(final_file.rows().size(), 3u) << "the rewritten HDF5 file holds every row";
    final_file.finish();

    // another study's file is refused with a message naming the file
    try {
        StudyFile other(path, smoke("seed: 2\n"), 0, true);
        FAIL() << "a file of another study was accepted";
    } catch (const RunError& e) {
        EXPECT_NE(std::string(e.what()).find("different study"), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
}

TEST(StudyFile, AnotherBuildIsRefusedUnlessAcceptedAndThenListed) {
    const std::string path = (std::filesystem::temp_directory_path() / "hopper_study_build_test.h5").string();
    std::filesystem::remove(path);
    const StudyDesc st = smoke();
    {
        StudyFile f(path, st, 0, true);
        f.append(row(0, 0));
        f.finish();
    }
    const std::string earlier = "hopper 0.1.0 (git 0123456789ab)";
    {
        H5Handle file = h5_open_file(path, true);
        H5Adelete(file, "program");
        H5Adelete(file, "builds");
        h5_write_string_attribute(file, "program", earlier);  // as an earlier build left it
    }
    try {
        StudyFile f(path, st, 0, true);
        FAIL() << "rows of another build were continued";
    } catch (const RunError& e) {
        EXPECT_NE(std::string(e.what()).find("was written by " + earlier), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("--accept-build"), std::string::npos) << e.what();
    }
    {
        StudyFile f(path, st, 0, true, 5.0, true);
        EXPECT_EQ(f.rows().size(), 1u);
        f.append(row(0, 1));
        f.finish();
    }
    H5Handle file = h5_open_file(path, false);
    EXPECT_EQ(h5_read_string_attribute(file, "program"), build_id());
    EXPECT_EQ(h5_read_string_attribute(file, "builds"), earlier + "\n" + build_id());
    StudyFile same(path, st, 0, true);  // now this build's own file: no flag needed
    EXPECT_EQ(same.rows().size(), 2u);
    same.finish();
    std::filesystem::remove(path);
}

TEST(StudyFile, EachConfigurationNamesThePackItOpens) {
    const std::string path = (std::filesystem::temp_directory_path() / "hopper_study_pack_test.h5").string();
    std::filesystem::remove(path);
    // the orifice and the discharge keys leave the pack as it is; the stiffness pours another
    const StudyDesc st = smoke("sweep:\n  young_modulus_scale: [1.0, 0.5]\n"
                               "  funnel.orifice_diameter: [2.4 d, 2.6 d]\n");
    ASSERT_EQ(st.configurations.size(), 4u);
    {
        StudyFile f(path, st, 0, true);
        f.finish();
    }
    H5Handle file = h5_open_file(path, false);
    std::vector<int64_t> pack;
    for (const StudyConfiguration& c : st.configurations) {
        H5Handle g(H5Gopen2(file, ("scenes/" + std::to_string(c.index)).c_str(), H5P_DEFAULT), "scene group");
        pack.push_back(h5_read_int_attribute(g, "pack"));
    }
    for (size_t i = 0; i < pack.size(); ++i)
        for (size_t j = 0; j < pack.size(); ++j) {
            const bool same_pack = st.configurations[i].pack_key == st.configurations[j].pack_key;
            EXPECT_EQ(pack[i] == pack[j], same_pack) << "configurations " << i << " and " << j;
        }
    EXPECT_EQ(std::set<int64_t>(pack.begin(), pack.end()).size(), 2u) << "two stiffnesses, two packs";
    std::filesystem::remove(path);
}

}  // namespace
