// Tests of the LAMMPS sphere data reader: the shared chute benchmark file, and one small
// hand-written file per kind of error.

#include "io/lammps_data.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "io/input_error.hpp"

namespace ballast::io {
namespace {

namespace fs = std::filesystem;

const std::string chute_file = std::string(BALLAST_SHARED_DIR) + "/bench/chute/data.chute32k";

TEST(LammpsDataChute, ReadsCountsBoxAndAtoms) {
  ASSERT_TRUE(fs::exists(chute_file)) << "shared benchmark file missing: " << chute_file;
  const auto start = std::chrono::steady_clock::now();
  const LammpsData data = read_lammps_data(chute_file);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  RecordProperty("read_seconds", std::to_string(seconds));

  EXPECT_EQ(data.atom_count, 32000);
  EXPECT_EQ(data.atom_types, 2);
  ASSERT_EQ(data.atoms.size(), 32000u);
  const auto base = std::count_if(data.atoms.begin(), data.atoms.end(),
                                  [](const LammpsAtom& a) { return a.type == 2; });
  const auto flowing = std::count_if(data.atoms.begin(), data.atoms.end(),
                                     [](const LammpsAtom& a) { return a.type == 1; });
  EXPECT_EQ(base, 800);
  EXPECT_EQ(flowing, 31200);

  EXPECT_EQ(data.lo, Vec3(0.0, 0.0, 0.0));
  EXPECT_EQ(data.hi, Vec3(40.0, 20.0, 37.151986183805825));

  const LammpsAtom& first = data.atoms.front();
  EXPECT_EQ(first.id, 1);
  EXPECT_EQ(first.type, 2);
  EXPECT_EQ(first.diameter, 1.0);
  EXPECT_EQ(first.density, 1.0);
  EXPECT_EQ(first.x, Vec3(0.5673401690867451, 0.4862218409246867, 0.5457206318135004));
  EXPECT_EQ(first.image, (std::array<int, 3>{0, 0, 0}));
  EXPECT_EQ(first.v, Vec3::Zero());
  EXPECT_EQ(first.w, Vec3::Zero());

  // Last line of Atoms and of Velocities: id 17265.
  const LammpsAtom& last = data.atoms.back();
  EXPECT_EQ(last.id, 17265);
  EXPECT_EQ(last.x, Vec3(31.25225345161723, 11.59971691226522, 18.577488158244027));
  EXPECT_EQ(last.v, Vec3(1.5116490876132511, -0.053805142178748606, -0.0027893104267584946));
  EXPECT_EQ(last.w, Vec3(0.02655804403569755, -0.28322860335078215, 0.5139627758444902));

  // Line 821: id 1580 with image flags 0 1 0, unwrapped by Ly = 20.
  const auto it = std::find_if(data.atoms.begin(), data.atoms.end(),
                               [](const LammpsAtom& a) { return a.id == 1580; });
  ASSERT_NE(it, data.atoms.end());
  EXPECT_EQ(it->image, (std::array<int, 3>{0, 1, 0}));
  EXPECT_DOUBLE_EQ(it->x.y(), 0.020995728353940517 + 20.0);

  // Every atom has a velocity; every flowing one moves, the frozen base does not.
  EXPECT_TRUE(data.has_velocities);
  for (const LammpsAtom& a : data.atoms) {
    if (a.type == 2) {
      EXPECT_EQ(a.v, Vec3::Zero()) << "base atom " << a.id;
    } else {
      EXPECT_GT(a.v.norm(), 0.0) << "flowing atom " << a.id;
    }
  }
}

/// A fresh temporary folder per test for hand-written data files.
class LammpsDataFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("ballast_lammps_data_" + std::string(info->name()) + "_" +
            std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string write(const std::string& text) {
    const fs::path path = dir_ / "test.data";
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
  }

  /// Reads `text` as a data file and checks the error names the file, key and line.
  void expect_error(const std::string& text, const std::string& key, int line,
                    const std::string& problem_part) {
    const std::string path = write(text);
    try {
      (void)read_lammps_data(path);
      ADD_FAILURE() << "no InputError for key '" << key << "' at line " << line;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.key(), key);
      EXPECT_EQ(e.line(), line);
      EXPECT_NE(e.problem().find(problem_part), std::string::npos) << e.what();
      const std::string what = e.what();
      EXPECT_NE(what.find(path + ":" + std::to_string(line)), std::string::npos) << what;
    }
  }

  fs::path dir_;
};

// Lines 1-8; the Atoms keyword is on line 9, atoms on 11 and 12, Velocities on 14, velocities
// on 16 and 17.
const std::string header =
    "LAMMPS data file for a test\n"
    "\n"
    "2 atoms\n"
    "1 atom types\n"
    "0 10 xlo xhi\n"
    "0 10 ylo yhi\n"
    "0 10 zlo zhi\n"
    "\n";
const std::string atoms_keyword = "Atoms # sphere\n\n";
const std::string atom_1 = "1 1 1.0 1.0 1.0 1.0 1.0 0 0 0\n";
const std::string atom_2 = "2 1 1.0 1.0 3.0 3.0 3.0 0 0 0\n";
const std::string velocities_keyword = "\nVelocities\n\n";
const std::string velocity_1 = "1 0.1 0.2 0.3 0.4 0.5 0.6\n";
const std::string velocity_2 = "2 0 0 0 0 0 0\n";

TEST_F(LammpsDataFile, ReadsHeaderExtrasImagesAndSkippedSections) {
  const std::string path = write(
      "LAMMPS data file, 3 atoms (the title line is never parsed)\n"
      "\n"
      "3 atoms\n"
      "2 atom types\n"
      "0 bonds   # skipped\n"
      "1 extra bond per atom\n"
      "0 10 xlo xhi\n"
      "-1 1 ylo yhi\n"
      "0 5 zlo zhi   # comment\n"
      "0.5 0.25 0.125 xy xz yz\n"
      "\n"
      "Masses\n"
      "\n"
      "1 1.0\n"
      "2 2.0\n"
      "\n"
      "Atoms # sphere\n"
      "\n"
      "1 1 1.0 2.0 1.0 0.0 0.5 0 0 0\n"
      "2 2 0.5 1.0 9.5 0.5 1.0 1 -1 0   # an atom one box to the right\r\n"
      "3 1 1.0 1.0 2.0 -0.5 4.0 -2 0 1\n"
      "\n"
      "Velocities\n"
      "\n"
      "3 0.1 0.2 0.3 0.4 0.5 0.6\n"
      "1 1 2 3 4 5 6\n"
      "2 0 0 0 0 0 -1e-3\n");
  const LammpsData data = read_lammps_data(path);
  EXPECT_EQ(data.atom_count, 3);
  EXPECT_EQ(data.atom_types, 2);
  EXPECT_EQ(data.lo, Vec3(0.0, -1.0, 0.0));
  EXPECT_EQ(data.hi, Vec3(10.0, 1.0, 5.0));
  ASSERT_EQ(data.atoms.size(), 3u);
  EXPECT_EQ(data.atoms[0].density, 2.0);
  EXPECT_EQ(data.atoms[1].diameter, 0.5);
  EXPECT_EQ(data.atoms[1].image, (std::array<int, 3>{1, -1, 0}));
  // x + ix*Lx + iy*xy + iz*xz, y + iy*Ly + iz*yz, z + iz*Lz
  EXPECT_DOUBLE_EQ(data.atoms[1].x.x(), 9.5 + 10.0 - 0.5);
  EXPECT_DOUBLE_EQ(data.atoms[1].x.y(), 0.5 - 2.0);
  EXPECT_DOUBLE_EQ(data.atoms[1].x.z(), 1.0);
  EXPECT_DOUBLE_EQ(data.atoms[2].x.x(), 2.0 - 20.0 + 0.25);
  EXPECT_DOUBLE_EQ(data.atoms[2].x.y(), -0.5 + 0.125);
  EXPECT_DOUBLE_EQ(data.atoms[2].x.z(), 4.0 + 5.0);
  EXPECT_TRUE(data.has_velocities);
  EXPECT_EQ(data.atoms[0].v, Vec3(1.0, 2.0, 3.0));
  EXPECT_EQ(data.atoms[0].w, Vec3(4.0, 5.0, 6.0));
  EXPECT_EQ(data.atoms[1].w, Vec3(0.0, 0.0, -1e-3));
  EXPECT_EQ(data.atoms[2].v, Vec3(0.1, 0.2, 0.3));
}

TEST_F(LammpsDataFile, SevenColumnsWithoutVelocities) {
  const std::string path =
      write(header + "Atoms\n\n1 1 1.0 1.0 1.0 2.0 3.0\n2 1 1.0 1.0 4.0 5.0 6.0\n");
  const LammpsData data = read_lammps_data(path);
  ASSERT_EQ(data.atoms.size(), 2u);
  EXPECT_EQ(data.atoms[1].x, Vec3(4.0, 5.0, 6.0));
  EXPECT_EQ(data.atoms[1].image, (std::array<int, 3>{0, 0, 0}));
  EXPECT_FALSE(data.has_velocities);
  EXPECT_EQ(data.atoms[0].v, Vec3::Zero());
}

TEST_F(LammpsDataFile, MissingFile) {
  const std::string path = (dir_ / "no_such.data").string();
  try {
    (void)read_lammps_data(path);
    ADD_FAILURE() << "no InputError for a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

TEST_F(LammpsDataFile, AtomStyleOtherThanSphere) {
  expect_error(header + "Atoms # atomic\n\n1 1 1.0 1.0 1.0\n2 1 3.0 3.0 3.0\n", "Atoms", 9,
               "'atomic'");
}

TEST_F(LammpsDataFile, WrongColumnCount) {
  expect_error(header + atoms_keyword + atom_1 + "2 1 1.0 1.0 3.0 3.0 3.0 0\n", "Atoms", 12,
               "found 8");
  expect_error(header + atoms_keyword + atom_1 + atom_2 + velocities_keyword + velocity_1 +
                   "2 0 0 0 0 0\n",
               "Velocities", 17, "found 6");
}

TEST_F(LammpsDataFile, NonNumericValue) {
  expect_error(header + atoms_keyword + "1 1 1.0 1.0 abc 1.0 1.0 0 0 0\n" + atom_2, "Atoms", 11,
               "'abc'");
  expect_error(header + atoms_keyword + atom_1 + "2 1 1.0 1.0 3.0 3.0 3.0 0 0.5 0\n", "Atoms", 12,
               "'0.5'");
  expect_error(header + atoms_keyword + atom_1 + atom_2 + velocities_keyword + velocity_1 +
                   "2 0 0 nan 0 0 0\n",
               "Velocities", 17, "'nan'");
  expect_error("title\n\n2x atoms\n", "atoms", 3, "'2x'");
}

TEST_F(LammpsDataFile, AtomCountMismatch) {
  expect_error(header + atoms_keyword + atom_1, "Atoms", 9, "has 1 lines");
  expect_error(header + atoms_keyword + atom_1 + atom_2 + "3 1 1.0 1.0 5.0 5.0 5.0 0 0 0\n",
               "Atoms", 13, "more Atoms lines");
  expect_error(header, "Atoms", 8, "without an Atoms section");
}

TEST_F(LammpsDataFile, DuplicateId) {
  expect_error(header + atoms_keyword + atom_1 + "1 1 1.0 1.0 3.0 3.0 3.0 0 0 0\n", "Atoms", 12,
               "first on line 11");
}

TEST_F(LammpsDataFile, VelocityForUnknownId) {
  expect_error(header + atoms_keyword + atom_1 + atom_2 + velocities_keyword + velocity_1 +
                   "7 0 0 0 0 0 0\n",
               "Velocities", 17, "atom id 7");
}

TEST_F(LammpsDataFile, VelocityMissingOrTwice) {
  expect_error(header + atoms_keyword + atom_1 + atom_2 + velocities_keyword + velocity_1,
               "Velocities", 14, "atom 2 has no velocity");
  expect_error(header + atoms_keyword + atom_1 + atom_2 + velocities_keyword + velocity_1 +
                   velocity_1,
               "Velocities", 17, "second velocity");
  expect_error(header + "Velocities\n\n" + velocity_1, "Velocities", 9, "after the Atoms");
}

TEST_F(LammpsDataFile, UnknownSectionAndBadType) {
  expect_error(header + "Spheres\n\n" + atom_1, "Spheres", 9, "unknown section");
  expect_error(header + atoms_keyword + atom_1 + "2 3 1.0 1.0 3.0 3.0 3.0 0 0 0\n", "Atoms", 12,
               "between 1 and 1");
}

}  // namespace
}  // namespace ballast::io
