// The columns of `steadyhand export --csv`, shared with the Python module: the header, and one row
// written from the same values the module hands out.
#include "steadyhand/replays/export_columns.hpp"

#include <gtest/gtest.h>

namespace sh {
namespace {

TEST(ExportColumns, HeaderIsTheCsvHeader) {
  EXPECT_EQ(export_csv_header(),
            "tick,t_s,x,y,z,qw,qx,qy,qz,tx,ty,tz,tqw,tqx,tqy,tqz,fx,fy,fz,mx,my,mz,separation_mm,contact,power_mW");
}

TEST(ExportColumns, RowWritesEachValueAsItsKind) {
  TickOutput t;
  t.tick = 1500;
  t.tool.p = Vec3(1.5, -2.0, 0.25);
  t.wrench.force = Vec3(0.1, 0.0, -0.0);
  t.contact.separation = 3.0;
  t.contact.contact = true;
  t.power_mW = -12.5;
  const auto v = export_values(t, 0.001);
  EXPECT_EQ(v[0], 1500.0);
  EXPECT_EQ(v[1], 1500.0 * 0.001);
  EXPECT_EQ(v[23], 1.0);
  std::string row;
  append_export_row(row, t, 0.001);
  EXPECT_EQ(row, "1500,1.5,1.5,-2,0.25,1,0,0,0,0,0,0,1,0,0,0,0.1,0,-0,0,0,0,3,1,-12.5\n");
}

}  // namespace
}  // namespace sh
