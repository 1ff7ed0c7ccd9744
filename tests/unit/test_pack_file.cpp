// Initial states from files (pour.mode: file, io/pack_file.hpp) and the overlap policy of
// given particles (scene/initial_overlaps.hpp): a pack written here as CSV and as a LAMMPS
// dump, overlapping by 1e-6 d (accepted, reported) or 0.05 d (refused with the ids), touching a
// wall by 1e-6 d or 0.1 d likewise; units, offset, ids, a 100,000-grain file in O(N).
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "scene/scene.hpp"

using namespace hopper;

namespace {

const std::string kDir = ::testing::TempDir();
constexpr Real d = 1e-3;

std::string scene_with(const std::string& pour) {
    return "particles:\n  diameter: 1.0e-3\nfunnel:\n  diameter: 15 d\n  orifice_diameter: 3 d\n"
           "pour:\n" + pour;
}

/// A row of spheres along x at height z, centres `gap` closer than touching (gap < 0: apart).
void write_csv(const std::string& path, int n, Real z, Real overlap, bool velocities = true) {
    std::ofstream f(path);
    f << "# a pack\nid,x,y,z" << (velocities ? ",vx,vy,vz" : "") << "\n";
    for (int i = 0; i < n; ++i) {
        f << fmt::format("{},{:.17g},0,{:.17g}", 100 + i, -5 * d + i * (d - overlap), z);
        if (velocities) f << fmt::format(",{},0,0", 0.01 * i);
        f << "\n";
    }
}

std::string error_of(const std::string& text) {
    try {
        parse_scene(text, kDir + "/pack_scene.yaml");
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(PackFile, CsvPackWithNanometreOverlapsIsAcceptedAndReported) {
    const std::string csv = kDir + "/pack_ok.csv";
    write_csv(csv, 8, 5 * d, 1e-6 * d);
    const SceneDesc s = parse_scene(scene_with("  mode: file\n  file: pack_ok.csv\n"), kDir + "/pack_scene.yaml");
    ASSERT_EQ(s.count, 8);
    EXPECT_EQ(s.given[0].source_id, 100);
    EXPECT_DOUBLE_EQ(s.given[3].position.x, -5 * d + 3 * (d - 1e-6 * d));
    EXPECT_DOUBLE_EQ(s.given[3].velocity.x, 0.03);
    EXPECT_NE(s.initial_overlaps.find("7 particle contacts overlap by up to 1e-06 d"), std::string::npos)
        << s.initial_overlaps;
    EXPECT_NE(s.text.find("pour.file"), std::string::npos) << "the scene's identity names the pack";
}

TEST(PackFile, DeepOverlapsAreRefusedWithTheIds) {
    const std::string csv = kDir + "/pack_deep.csv";
    write_csv(csv, 4, 5 * d, 0.05 * d);
    const std::string e = error_of(scene_with("  mode: file\n  file: pack_deep.csv\n"));
    EXPECT_NE(e.find("pack_scene.yaml:8"), std::string::npos) << e;  // the line of pour.file
    EXPECT_NE(e.find("id 101 at (-0.00405"), std::string::npos) << e;
    EXPECT_NE(e.find("overlaps id 100"), std::string::npos) << e;
    EXPECT_NE(e.find("by 0.05 d"), std::string::npos) << e;
    write_csv(kDir + "/pack_deeper.csv", 4, 5 * d, 0.1 * d);
    EXPECT_NE(error_of(scene_with("  mode: file\n  file: pack_deeper.csv\n")).find("by 0.1 d"), std::string::npos);
    // a larger tolerance accepts them
    EXPECT_NO_THROW(parse_scene(scene_with("  mode: file\n  file: pack_deep.csv\n  overlap_tolerance: 0.06 d\n"),
                                kDir + "/pack_scene.yaml"));
}

TEST(PackFile, WallOverlapsFollowTheSamePolicy) {
    const std::string touching = kDir + "/pack_floor.csv";
    write_csv(touching, 3, 0.5 * d - 1e-6 * d, -0.5 * d);  // on the floor, 1e-6 d into it
    const SceneDesc s = parse_scene(scene_with("  mode: file\n  file: pack_floor.csv\n"), kDir + "/pack_scene.yaml");
    EXPECT_NE(s.initial_overlaps.find("3 wall contacts by up to 1e-06 d"), std::string::npos) << s.initial_overlaps;
    const std::string sunk = kDir + "/pack_sunk.csv";
    write_csv(sunk, 3, 0.4 * d, -0.5 * d);  // 0.1 d into the floor (and the closed baffle)
    const std::string e = error_of(scene_with("  mode: file\n  file: pack_sunk.csv\n"));
    EXPECT_NE(e.find("overlaps a wall by 0.1 d"), std::string::npos) << e;
}

TEST(PackFile, LammpsDumpUnitsOffsetAndStep) {
    const std::string dump = kDir + "/pack.dump";
    {
        std::ofstream f(dump);
        for (int step : {1000, 2000}) {
            f << "ITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n"
              << "-10 10\n-10 10\n0 60\nITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius\n";
            f << "7 1 0 0 " << (step == 1000 ? 8 : 5) << " 0 0 -1 0 0 2 0.5\n";
            f << "3 1 2 0 5 0 0 0 0 0 0 0.5\n";
        }
    }
    // in millimetres, shifted up by a millimetre: the last snapshot by default
    SceneDesc s = parse_scene(scene_with("  mode: file\n  file: pack.dump\n  units: mm\n  offset: [0, 0, 1.0e-3]\n"),
                              kDir + "/pack_scene.yaml");
    ASSERT_EQ(s.count, 2);
    EXPECT_EQ(s.given[0].source_id, 3);  // sorted by id
    EXPECT_DOUBLE_EQ(s.given[1].position.z, 6e-3);
    EXPECT_DOUBLE_EQ(s.given[1].velocity.z, -1e-3);
    EXPECT_DOUBLE_EQ(s.given[1].angular_velocity.z, 2);
    EXPECT_EQ(s.given[1].diameter, 0) << "radius 0.5 mm is the scene's diameter";
    s = parse_scene(scene_with("  mode: file\n  file: pack.dump\n  units: mm\n  step: 1000\n"), kDir + "/pack_scene.yaml");
    EXPECT_DOUBLE_EQ(s.given[1].position.z, 8e-3);
    EXPECT_NE(error_of(scene_with("  mode: file\n  file: pack.dump\n  units: mm\n  step: 1500\n")).find("no snapshot of TIMESTEP 1500"),
              std::string::npos);
}

TEST(PackFile, BadFilesNameTheProblem) {
    {
        std::ofstream f(kDir + "/no_z.csv");
        f << "id,x,y\n1,0,0\n";
    }
    EXPECT_NE(error_of(scene_with("  mode: file\n  file: no_z.csv\n")).find("the columns lack z"), std::string::npos);
    {
        std::ofstream f(kDir + "/bad_number.csv");
        f << "id,x,y,z\n1,0,0,5e-3\n2,0.002,zero,5e-3\n";
    }
    EXPECT_NE(error_of(scene_with("  mode: file\n  file: bad_number.csv\n")).find("bad_number.csv:3:3: column 'y': 'zero' is not a number"),
              std::string::npos);
    EXPECT_NE(error_of(scene_with("  mode: file\n  file: missing.csv\n")).find("no such file"), std::string::npos);
    EXPECT_NE(error_of(scene_with("  mode: file\n  file: pack.txt\n")).find("give pour.format"), std::string::npos);
    {
        std::ofstream f(kDir + "/twice.csv");
        f << "id,x,y,z\n1,0,0,5e-3\n1,0.002,0,5e-3\n";
    }
    EXPECT_NE(error_of(scene_with("  mode: file\n  file: twice.csv\n")).find("id 1 is given twice"), std::string::npos);
}

TEST(PackFile, NonFiniteValuesAreRefusedWithFileLineAndColumn) {
    {
        std::ofstream f(kDir + "/nan.csv");
        f << "id,x,y,z,vx,vy,vz\n1,0,0,5e-3,0,0,0\n2,0.002,0,nan,0,0,0\n";
    }
    EXPECT_NE(error_of(scene_with("  mode: file\n  file: nan.csv\n")).find("nan.csv:3:4: column 'z': 'nan' is not a finite number"),
              std::string::npos) << error_of(scene_with("  mode: file\n  file: nan.csv\n"));
    {
        std::ofstream f(kDir + "/inf.dump");
        f << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id x y z vx vy vz\n1 0 0 5e-3 0 -inf 0\n";
    }
    EXPECT_NE(error_of(scene_with("  mode: file\n  file: inf.dump\n")).find("inf.dump:6:6: column 'vy': '-inf' is not a finite number"),
              std::string::npos) << error_of(scene_with("  mode: file\n  file: inf.dump\n"));
}

TEST(PackFile, ACentreOutsideTheFunnelPointsToTheFramesNotTheTolerance) {
    {
        std::ofstream f(kDir + "/outside.csv");  // the funnel's radius is 7.5 d: x = 20 d is outside
        f << "id,x,y,z\n1,0,0,5e-3\n2,0.02,0,5e-3\n";
    }
    const std::string e = error_of(scene_with("  mode: file\n  file: outside.csv\n"));
    EXPECT_NE(e.find("outside the funnel"), std::string::npos) << e;
    EXPECT_NE(e.find("id 2 at (0.02, 0, 0.005) m"), std::string::npos) << e;
    EXPECT_NE(e.find("pour.offset"), std::string::npos) << e;
    EXPECT_EQ(e.find("tolerance"), std::string::npos) << "raising the tolerance cannot help: " << e;
}

// 100,000 grains on a simple cubic lattice, touching: read and checked in O(N)
TEST(PackFile, AHundredThousandGrainsLoadInSeconds) {
    const std::string csv = kDir + "/pack_100k.csv";
    {
        std::ofstream f(csv);
        f << "id,x,y,z\n";
        int id = 0;
        for (int k = 0; id < 100000; ++k)
            for (int j = -4; j <= 4 && id < 100000; ++j)
                for (int i = -4; i <= 4 && id < 100000; ++i)
                    if (i * i + j * j <= 16) f << fmt::format("{},{},{},{}\n", id++, i * d, j * d, (0.5 + k) * d);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const SceneDesc s = parse_scene("particles:\n  diameter: 1.0e-3\nfunnel:\n  diameter: 15 d\n  orifice_diameter: 3 d\n"
                                    "pour:\n  mode: file\n  file: pack_100k.csv\n  height: 2000 d\n",
                                    kDir + "/pack_scene.yaml");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(s.count, 100000);
    EXPECT_LT(seconds, 20.0) << "a quadratic check would take hours";
    std::printf("100,000 grains read and checked in %.2f s\n", seconds);
}

TEST(PackFile, LammpsDataFileOfAtomStyleGranular) {
    {
        std::ofstream f(kDir + "/pack.data");
        f << "a pack\n\n2 atoms\n1 atom types\n\n-8 8 xlo xhi\n-8 8 ylo yhi\n-1 30 zlo zhi\n\nAtoms\n\n"
             "7 1 1.0 2500 0 0 5 0 0 0\n3 1 1.0 2500 2 0 5\n\nVelocities\n\n3 0.1 0 0 0 0 2\n7 0 0 -0.5 1 0 0\n";
    }
    const SceneDesc s = parse_scene(scene_with("  mode: file\n  file: pack.data\n  units: mm\n"), kDir + "/pack_scene.yaml");
    ASSERT_EQ(s.count, 2);
    EXPECT_EQ(s.given[0].source_id, 3);  // sorted by id
    EXPECT_DOUBLE_EQ(s.given[0].position.x, 2e-3);
    EXPECT_DOUBLE_EQ(s.given[0].velocity.x, 1e-4);  // mm/s
    EXPECT_DOUBLE_EQ(s.given[0].angular_velocity.z, 2);
    EXPECT_DOUBLE_EQ(s.given[1].velocity.z, -5e-4);
    {
        std::ofstream f(kDir + "/short.data");
        f << "a pack\n\n1 atoms\n\nAtoms\n\n1 1 1.0 0 0 5\n";
    }
    EXPECT_NE(error_of(scene_with("  mode: file\n  file: short.data\n")).find("short.data:7: Atoms row has 6 values"),
              std::string::npos) << error_of(scene_with("  mode: file\n  file: short.data\n"));
}

TEST(PackFile, TheIdColumnNeedNotComeFirst) {
    {
        std::ofstream f(kDir + "/id_last.csv");
        f << "x,y,z,id\n0,0,5e-3,42\n0.002,0,5e-3,17\n";
    }
    const SceneDesc s = parse_scene(scene_with("  mode: file\n  file: id_last.csv\n"), kDir + "/pack_scene.yaml");
    ASSERT_EQ(s.count, 2);
    EXPECT_EQ(s.given[0].source_id, 17);
    EXPECT_DOUBLE_EQ(s.given[0].position.x, 0.002);
    EXPECT_EQ(s.given[1].source_id, 42);
}
