// The per-tick columns shared by `steadyhand export` (--csv, --hdf5) and the Python module: the
// table itself, the header, and one row of a stepped session written from the same values.
#include "steadyhand/replays/export_columns.hpp"

#include "steadyhand/engine/run_loop.hpp"
#include "steadyhand/engine/session_options.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace sh {
namespace {

constexpr const char* kCsvHeader =
    "tick,t_s,x,y,z,qw,qx,qy,qz,tx,ty,tz,tqw,tqx,tqy,tqz,fx,fy,fz,mx,my,mz,separation_mm,contact,power_mW,"
    "ztx,zty,ztz,zrx,zry,zrz,work_mJ,stored_mJ,dissipated_mJ,progress,phase,state_hash";

TEST(ExportColumns, NamesAreUniqueWithAUnitAndTheHandColumnsLast) {
  std::set<std::string> names;
  for (std::size_t k = 0; k < kExportColumnCount; ++k) {
    const ExportColumn& c = kExportColumns[k];
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    EXPECT_NE(std::string(c.unit), "") << c.name;
    EXPECT_NE(std::string(c.description), "") << c.name;
    EXPECT_EQ(c.hand, k >= kExportColumnCount - kExportHandColumnCount) << c.name;
  }
}

TEST(ExportColumns, HeaderHasTheHandColumnsOnlyForAHandTargetSession) {
  SessionOptions so;
  SessionConfig c = so.build();
  c.input = InputKind::ToolPose;
  EXPECT_EQ(export_csv_header(export_column_count(c)), kCsvHeader);
  c.input = InputKind::HandTarget;
  EXPECT_EQ(export_csv_header(export_column_count(c)), std::string(kCsvHeader) + ",hx,hy,hz,hqw,hqx,hqy,hqz");
}

TEST(ExportColumns, RowHoldsTheTickTheConstraintAndTheHandTarget) {
  SessionOptions so;
  SessionConfig c = so.build();
  c.input = InputKind::HandTarget;
  Session s(c);
  RunLoop loop(s);
  TickInput in;
  in.pose.p = Vec3(1.5, -2.0, 0.25);
  TickOutput out;
  for (int k = 0; k < 3; ++k) out = loop.step(in);
  const ExportRow r = export_row(s, in, out);
  EXPECT_EQ(r.integer[0], 2U);
  EXPECT_EQ(r.real[1], 2.0 * c.params.dt);
  EXPECT_EQ(r.real[2], out.tool.p.x());
  EXPECT_EQ(r.real[16], out.wrench.force.x());
  EXPECT_EQ(r.integer[23], out.contact.contact ? 1U : 0U);
  EXPECT_EQ(r.real[25], s.constraint_state().z_t.x());
  EXPECT_EQ(r.real[31], s.constraint_state().energy.work_mJ);
  EXPECT_EQ(r.integer[35], static_cast<std::uint64_t>(out.phase));
  EXPECT_EQ(r.integer[36], out.state_hash);
  EXPECT_NE(r.integer[36], 0U);
  EXPECT_EQ(r.real[37], 1.5);
  EXPECT_EQ(r.real[39], 0.25);
  std::string row;
  append_export_row(row, r, kExportColumnCount);
  EXPECT_EQ(row.rfind("2,0.002,", 0), 0U) << row;
  EXPECT_NE(row.find("," + std::to_string(out.state_hash) + ",1.5,-2,0.25,"), std::string::npos) << row;
  EXPECT_EQ(row.back(), '\n');
}

}  // namespace
}  // namespace sh
