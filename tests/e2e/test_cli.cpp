// The hopper command line as a user meets it: help, info, bad scenes with their exit code and
// file:line message, a run that writes results, snapshots with XDMF, and a CLI restart.
#include <gtest/gtest.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "io/hdf5_handle.hpp"
#include "io/results_file.hpp"

using namespace hopper;
namespace fs = std::filesystem;

namespace {

struct Output {
    int code;
    std::string text;  ///< stdout and stderr together
};

Output run_hopper(const std::string& args) {
    const std::string cmd = std::string(HOPPER_EXE) + " " + args + " 2>&1";
    FILE* pipe = popen(cmd.c_str(), "r");
    Output out{-1, {}};
    std::array<char, 4096> buf;
    while (std::fgets(buf.data(), buf.size(), pipe)) out.text += buf.data();
    const int status = pclose(pipe);
    out.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return out;
}

/// A fresh folder per test process (ctest runs each test in its own process, in parallel).
fs::path temp_dir() {
    static const fs::path d = [] {
        const fs::path p = fs::temp_directory_path() / ("hopper_cli_test_" + std::to_string(getpid()));
        fs::remove_all(p);
        fs::create_directories(p);
        return p;
    }();
    return d;
}

std::string write_file(const std::string& name, const std::string& text) {
    const fs::path p = temp_dir() / name;
    std::ofstream(p) << text;
    return p.string();
}

std::string read_text(const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

const std::string kTiny = HOPPER_SOURCE_DIR "/input/test_tiny_hopper.yaml";

// --stage-snapshots: the poured pile, the settled pile at the opening and the final state,
// each at its stage's step; the discharge curve counts up to the avalanche from t = 0.
void expect_stage_snapshots_and_curve(const fs::path& out, const ReplicaResult& r) {
    const Real dt = 2e-6;  // the tiny hopper's time step
    const H5Handle f = h5_open_file(out.string(), false);
    const H5Handle snaps = h5_open_or_create_group(f, "snapshots");
    for (const int64_t step : {int64_t(std::llround(r.pour_time / dt)),
                               int64_t(std::llround((r.pour_time + r.settle_time) / dt)), r.steps})
        EXPECT_TRUE(h5_exists(snaps, fmt::format("{:012d}", step))) << "no snapshot at step " << step;
    const H5Handle curve = h5_open_or_create_group(f, "discharge");
    const std::vector<double> t = h5_read_doubles(curve, "time");
    const std::vector<int64_t> exits = h5_read_ints(curve, "exits");
    ASSERT_EQ(t.size(), exits.size());
    ASSERT_GT(t.size(), 2u);
    EXPECT_EQ(t.front(), 0);
    EXPECT_NEAR(t.back(), r.discharge_time, 2 * dt * 100);
    EXPECT_EQ(exits.back(), r.avalanche_size);
    for (std::size_t k = 1; k < t.size(); ++k) {
        EXPECT_GT(t[k], t[k - 1]);
        EXPECT_GE(exits[k], exits[k - 1]);
    }
}

}  // namespace

TEST(Cli, HelpListsTheCommands) {
    const Output o = run_hopper("--help");
    EXPECT_EQ(o.code, 0);
    for (const char* cmd : {"run", "info", "bench"}) EXPECT_NE(o.text.find(cmd), std::string::npos);
    const Output r = run_hopper("run --help");
    EXPECT_EQ(r.code, 0);
    for (const char* opt : {"--out", "--threads", "--checkpoint-every", "--restart"})
        EXPECT_NE(r.text.find(opt), std::string::npos) << opt;
}

TEST(Cli, InfoPrintsFeaturesTimestepAnalysisAndMemory) {
    const Output o = run_hopper("info " HOPPER_SOURCE_DIR "/input/flat_D3.yaml");
    ASSERT_EQ(o.code, 0) << o.text;
    for (const char* what : {"friction (tangential history, rotation)", "flat bottom", "Rayleigh time",
                             "5.1164e-07", "steps per collision", "(coarse)", "memory estimate",
                             "cost of one replica", "67 layers entering", "if it clogs at start-up",
                             "replicas per GPU-hour"})
        EXPECT_NE(o.text.find(what), std::string::npos) << what << "\n" << o.text;
    const Output cone = run_hopper("info " HOPPER_SOURCE_DIR "/input/cone30_D3.yaml");
    ASSERT_EQ(cone.code, 0) << cone.text;
    EXPECT_NE(cone.text.find("cylinder + cone"), std::string::npos);
}

TEST(Cli, ReplicaBenchShowsWhereEachStagesTimeWent) {
    const Output o = run_hopper("bench --replica --scene " + kTiny + " --threads 1");
    ASSERT_EQ(o.code, 0) << o.text;
    for (const char* what : {"## 1 thread: s = ", "| pour | ", "| settle | ", "| discharge | ", "| clog window | ", "| all | ",
                             "steps per rebuild", "rebuilds' share", "insertions (share)", "listed / touching"})
        EXPECT_NE(o.text.find(what), std::string::npos) << what << "\n" << o.text;
}

TEST(Cli, BadScenesExitWithCodeAndFileLine) {
    const std::string base = read_text(kTiny);
    auto with = [&](const std::string& from, const std::string& to) {
        std::string s = base;
        const auto pos = s.find(from);
        EXPECT_NE(pos, std::string::npos) << from;
        return s.replace(pos, from.size(), to);
    };
    std::string overlapping = with("  count: 250\n", "");
    const std::string pour = "pour:\n  height: 16 d\n  seed: 13\n";
    overlapping.replace(overlapping.find(pour), pour.size(),
                        "pour:\n  mode: given\n  particles:\n    - {position: [0, 0, 5 d]}\n"
                        "    - {position: [0.5 d, 0, 5 d]}\n");
    const struct {
        std::string name, yaml, message;
    } cases[] = {
        {"unknown_key", base + "colour: blue\n", "unknown key 'colour'"},
        {"negative_radius", with("diameter: 1.0e-3", "diameter: -1.0e-3"), "must be positive"},
        {"wide_orifice", with("orifice_diameter: 2.4 d", "orifice_diameter: 9 d"), "not narrower than the funnel"},
        {"too_many", with("count: 250", "count: 25000"), "cannot fit"},
        {"unstable_dt", with("time_step: 2.0e-6", "time_step: 2.0e-5"), "cannot be stable"},
        {"overlapping", overlapping, "overlaps particle 0"},
    };
    for (const auto& c : cases) {
        const std::string path = write_file(c.name + ".yaml", c.yaml);
        const Output o = run_hopper("run " + path + " --quiet");
        EXPECT_EQ(o.code, kExitScene) << c.name << ": " << o.text;
        EXPECT_NE(o.text.find(c.message), std::string::npos) << c.name << ": " << o.text;
        EXPECT_NE(o.text.find(path + ":"), std::string::npos) << c.name << ": " << o.text;
        const Output info = run_hopper("info " + path);
        EXPECT_EQ(info.code, kExitScene) << c.name;
    }
    const Output missing = run_hopper("run /nonexistent/scene.yaml");
    EXPECT_EQ(missing.code, kExitScene);
    EXPECT_NE(missing.text.find("cannot open the scene file"), std::string::npos);
}

TEST(Cli, RunWritesResultsSnapshotsDischargeCurveAndXdmf) {
    std::string scene = read_text(kTiny);
    scene.replace(scene.find("  check_every: 100"), 18, "  check_every: 100\n  snapshot_every: 20000");
    const std::string path = write_file("snap.yaml", scene);
    const fs::path out = temp_dir() / "snap.h5";
    const Output o = run_hopper("run " + path + " --quiet --threads 2 --stage-snapshots --out " + out.string());
    ASSERT_EQ(o.code, 0) << o.text;
    EXPECT_NE(o.text.find("avalanche size s = "), std::string::npos) << o.text;
    const auto rows = ResultsFile::read_rows(out.string());
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows[0].reason, EndReason::Clogged);
    expect_stage_snapshots_and_curve(out, rows[0]);
    EXPECT_NE(o.text.find("s = " + std::to_string(rows[0].avalanche_size)), std::string::npos);
    // a second run does not silently replace finished results
    const Output again = run_hopper("run " + path + " --quiet --out " + out.string());
    EXPECT_EQ(again.code, kExitRunError);
    EXPECT_NE(again.text.find("--overwrite"), std::string::npos) << again.text;
    EXPECT_EQ(ResultsFile::read_rows(out.string()).size(), 1u);
    const std::string xmf = read_text(temp_dir() / "snap.xmf");
    EXPECT_NE(xmf.find("CollectionType=\"Temporal\""), std::string::npos);
    EXPECT_NE(xmf.find("snap.h5:/snapshots/000000020000/position"), std::string::npos);
    EXPECT_NE(xmf.find("Polyvertex"), std::string::npos);
}

TEST(Cli, RestartFromTheCheckpointGivesTheSameRow) {
    const fs::path full = temp_dir() / "full.h5", part = temp_dir() / "part.h5";
    const Output a = run_hopper("run " + kTiny + " --quiet --out " + full.string() + " --checkpoint-every 50000");
    ASSERT_EQ(a.code, 0) << a.text;
    const fs::path ck = temp_dir() / "full.checkpoint.h5";
    ASSERT_TRUE(fs::exists(ck));
    fs::copy_file(ck, temp_dir() / "copy.checkpoint.h5", fs::copy_options::overwrite_existing);
    const Output b = run_hopper("run " + kTiny + " --quiet --out " + part.string() + " --restart " +
                            (temp_dir() / "copy.checkpoint.h5").string());
    ASSERT_EQ(b.code, 0) << b.text;
    EXPECT_NE(b.text.find("restarted from"), std::string::npos);
    const auto ra = ResultsFile::read_rows(full.string()), rb = ResultsFile::read_rows(part.string());
    ASSERT_EQ(ra.size(), 1u);
    ASSERT_EQ(rb.size(), 1u);
    EXPECT_EQ(ra[0].avalanche_size, rb[0].avalanche_size);
    EXPECT_EQ(ra[0].clog_time, rb[0].clog_time);
    // a run writes its final state by default (tools/render shows the arch), and only that
    for (const fs::path& run : {full, part}) {
        H5Handle f = h5_open_file(run.string(), false);
        H5Handle snaps(H5Gopen2(f, "snapshots", H5P_DEFAULT), "snapshots");
        H5G_info_t info;
        H5Gget_info(snaps, &info);
        EXPECT_EQ(info.nlinks, 1u) << run;
        EXPECT_TRUE(h5_exists(snaps, fmt::format("{:012d}", ra[0].steps))) << "the snapshot is of the last step";
    }
    EXPECT_EQ(ra[0].steps, rb[0].steps);
    // the checkpoint was written during the discharge; the restarted run's curve is the whole one
    const auto curve = [](const fs::path& file) {
        const H5Handle f = h5_open_file(file.string(), false);
        const H5Handle g = h5_open_or_create_group(f, "discharge");
        return std::pair{h5_read_doubles(g, "time"), h5_read_ints(g, "exits")};
    };
    const auto [t_ck, exits_ck] = curve(ck);
    const auto [t_full, exits_full] = curve(full);
    const auto [t_part, exits_part] = curve(part);
    ASSERT_GT(t_ck.size(), 2u);
    EXPECT_LT(t_ck.size(), t_full.size());
    EXPECT_EQ(t_part, t_full);
    EXPECT_EQ(exits_part, exits_full);
    const Output wrong = run_hopper("run " HOPPER_SOURCE_DIR "/input/small_hopper.yaml --quiet --restart " + ck.string());
    EXPECT_EQ(wrong.code, kExitRunError);
    EXPECT_NE(wrong.text.find("different scene"), std::string::npos) << wrong.text;
}

// The accuracy benchmark's impact probes on a small grid: its CSV has one row per setting, and
// the errors against the reference shrink with the time step and stay within a few percent at
// the study's dt ~ 1 t_R (restitution; the contact time of the 2 m/s impact, 5 steps long, within
// 20 %).
TEST(Cli, AccuracyBenchErrorsShrinkWithTheTimeStep) {
    const fs::path csv = temp_dir() / "accuracy.csv";
    const Output o = run_hopper("bench --accuracy --reference-dt 0.25 --dt-fractions 0.5 1 "
                                "--stiffness-scales 1 --no-pile --csv " + csv.string());
    ASSERT_EQ(o.code, 0) << o.text;
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    ASSERT_NE(line.find("restitution_error"), std::string::npos) << line;
    std::map<double, std::vector<double>> rows;  // dt fraction -> the numeric fields
    while (std::getline(in, line)) {
        std::stringstream fields(line);
        std::string f;
        std::vector<double> v;
        for (int k = 0; std::getline(fields, f, ','); ++k)
            if (k >= 2) v.push_back(std::stod(f));
        rows[v.at(0)] = v;
    }
    ASSERT_EQ(rows.size(), 3u) << o.text;
    // fields from dt_fraction: 0 dt_fraction, 1 scale, 2 dt, 3 restitution, 4 contact time
    EXPECT_EQ(rows.at(0.25)[3], 0.0);
    EXPECT_GT(rows.at(0.5)[3], 0.0);
    EXPECT_LT(rows.at(0.5)[3], rows.at(1.0)[3]);
    EXPECT_LT(rows.at(0.5)[4], rows.at(1.0)[4]);
    EXPECT_LT(rows.at(1.0)[3], 0.05);
    EXPECT_LT(rows.at(1.0)[4], 0.20);
}
