// Out-of-range parameters are rejected with a message naming the key and the value.
#include "steadyhand/constraints/dfc.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace sh {
namespace {

using ::testing::HasSubstr;

std::string error_of(void (*mutate)(DfcParams&)) {
  DfcParams p;
  mutate(p);
  try {
    DfcModel::make(Method::DFC6, p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Params, TableOneIsTheDefault) {
  const DfcParams p;
  EXPECT_EQ(p.f_c, 3.0);
  EXPECT_EQ(p.sigma_t0, 1.0);
  EXPECT_EQ(p.sigma_t1, 0.0);
  EXPECT_EQ(p.sigma_t2, 0.0025);
  EXPECT_EQ(p.tau_c, 20.0);
  EXPECT_EQ(p.sigma_r0, 100.0);
  EXPECT_EQ(p.sigma_r1, 0.0);
  EXPECT_EQ(p.sigma_r2, 0.002);
  EXPECT_EQ(p.theta, 0.4);
  EXPECT_FALSE(validation_error(p).has_value());
  const DfcModel m = DfcModel::make(Method::DFC6, p);
  EXPECT_EQ(m.zt_css, 3.0);
  EXPECT_EQ(m.zr_css, 0.2);
}

TEST(Params, RejectsNegativeGainsZeroStiffnessAndBadTheta) {
  EXPECT_EQ(error_of([](DfcParams& p) { p.sigma_t2 = -1; }), "invalid parameter sigma_t2 = -1: must be >= 0");
  EXPECT_EQ(error_of([](DfcParams& p) { p.sigma_t0 = 0; }),
            "invalid parameter sigma_t0 = 0: the stiffness must be > 0");
  EXPECT_EQ(error_of([](DfcParams& p) { p.sigma_r0 = 0; }),
            "invalid parameter sigma_r0 = 0: the stiffness must be > 0");
  EXPECT_THAT(error_of([](DfcParams& p) { p.theta = 2.0; }),
              HasSubstr("invalid parameter theta = 2: must lie in [0, pi/2]"));
  EXPECT_THAT(error_of([](DfcParams& p) { p.theta = -0.1; }), HasSubstr("theta = -0.10000000000000001"));
  EXPECT_THAT(error_of([](DfcParams& p) { p.f_c = -3; }), HasSubstr("f_c = -3"));
  EXPECT_THAT(error_of([](DfcParams& p) { p.tau_c = std::nan(""); }),
              HasSubstr("tau_c = nan: must be a finite number"));
  EXPECT_THAT(error_of([](DfcParams& p) { p.dt = 0; }), HasSubstr("dt = 0: the time step must be > 0"));
  EXPECT_EQ(error_of([](DfcParams& p) { p.theta = 1.5707963267948966; }), "");
}

TEST(Params, RejectsACouplingOutsideZeroToOneAndABadCharacteristicLength) {
  EXPECT_EQ(error_of([](DfcParams& p) { p.coupling = 1.0; }), "invalid parameter coupling = 1: must lie in [0, 1)");
  EXPECT_EQ(error_of([](DfcParams& p) { p.coupling = -0.5; }), "invalid parameter coupling = -0.5: must lie in [0, 1)");
  EXPECT_EQ(error_of([](DfcParams& p) { p.coupling_length = 0.0; }),
            "invalid parameter coupling_length = 0: the characteristic length must be in (0, 1000] mm/rad");
  EXPECT_THAT(error_of([](DfcParams& p) { p.coupling_length = std::nan(""); }),
              HasSubstr("coupling_length = nan: must be a finite number"));
  EXPECT_EQ(error_of([](DfcParams& p) { p.coupling = 0.0; }), "");
  EXPECT_EQ(error_of([](DfcParams& p) { p.coupling = 0.99; }), "");
}

TEST(Params, CouplingDefaultsAndFieldsAreApartFromTableOne) {
  const DfcParams p;
  EXPECT_EQ(p.coupling, 0.2);
  EXPECT_EQ(p.coupling_length, 10.0);
  std::size_t n = 0, nc = 0;
  const DfcParamField* f = dfc_param_fields(&n);
  const DfcParamField* c = dfc_coupling_fields(&nc);
  EXPECT_EQ(n, 10u) << "Table I and dt: what recordings list";
  ASSERT_EQ(nc, 2u);
  EXPECT_EQ(c[0].key, "coupling");
  EXPECT_EQ(c[1].key, "coupling_length");
  for (std::size_t i = 0; i < n; ++i) EXPECT_NE(f[i].key, "coupling");
  EXPECT_FALSE(DfcModel::make(Method::DFC6, p).coupled) << "only DFC6C reads the coupling";
  EXPECT_TRUE(DfcModel::make(Method::DFC6C, p).coupled);
}

TEST(Methods, ParseAndNameRoundTrip) {
  for (Method m : kEveryMethod) EXPECT_EQ(parse_method(method_name(m)), m);
  EXPECT_EQ(parse_method("dfc6c"), Method::DFC6C);
  EXPECT_EQ(kAllMethods.size(), 5u) << "the paper's five stay the default";
  EXPECT_EQ(parse_method("dfc6"), Method::DFC6);
  EXPECT_FALSE(parse_method("DFC7").has_value());
  EXPECT_FALSE(parse_method("").has_value());
}

}  // namespace
}  // namespace sh
