// The wall table of a snapshot written in the cycle servo's older 84-column format (before its
// hold and travel fit): read while no cycle was under way, refused with the wall named otherwise.

#include "io/hdf5_file.hpp"
#include "io/snapshot_layout.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <hdf5.h>

namespace ballast::io {
namespace {
namespace fs = std::filesystem;

class SnapshotLayoutTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = fs::temp_directory_path() /
            ("ballast_layout_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".h5");
    fs::remove(path_);
  }
  void TearDown() override { fs::remove(path_); }

  /// Writes a sleeper's wall table, its cycle-servo dataset replaced by the older layout with
  /// the drive's travel amplitude and `cycle` in the state's first column.
  void write_older(double cycle) {
    std::vector<Wall> walls;
    walls.emplace_back("sleeper", 0, WallGeometry::plane(Vec3::Zero(), Vec3::UnitZ()), 0.0);
    WallDrive d;
    d.kind = WallDrive::Kind::cycle_servo;
    d.travel_amplitude = 2e-3;
    walls.front().set_drive(d);
    h5::File f = h5::File::create(path_);
    layout::write_walls(f, layout::wall_table(walls));
    ASSERT_GE(H5Ldelete(f.id(), "/walls/cycle_servo", H5P_DEFAULT), 0);
    std::vector<double> older(layout::cycle_servo_columns_before_hold, 0.0);
    older[0] = d.travel_amplitude;
    older[1] = cycle;
    f.write<double>("/walls/cycle_servo", older, layout::cycle_servo_columns_before_hold);
    f.close();
  }

  fs::path path_;
};

TEST_F(SnapshotLayoutTest, OlderCycleServoColumnsAreReadBeforeTheServoStarted) {
  write_older(-1.0);
  const layout::WallTable t = layout::read_walls(h5::File::open(path_));
  ASSERT_EQ(t.cycle_servo.size(), layout::cycle_servo_columns);
  EXPECT_EQ(t.cycle_servo[0], 2e-3);
  const CycleServoState fresh = CycleServoState::unpacked(&t.cycle_servo[1]);
  EXPECT_EQ(fresh.cycle, -1);
  EXPECT_EQ(fresh.packed(), CycleServoState{}.packed());
}

TEST_F(SnapshotLayoutTest, OlderCycleServoColumnsInsideACycleAreRefusedWithTheWallNamed) {
  write_older(3.0);
  try {
    (void)layout::read_walls(h5::File::open(path_));
    ADD_FAILURE() << "a cycle under way in the older layout was accepted";
  } catch (const h5::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'sleeper'"), std::string::npos) << what;
    EXPECT_NE(what.find("cycle 3"), std::string::npos) << what;
    EXPECT_NE(what.find(path_.string()), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace ballast::io
