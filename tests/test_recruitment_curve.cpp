// The stimulation -> excitation recruitment curve (muscles/recruitment_curve.h)
// and its wrapper around any muscle model.
#include <catch2/catch.hpp>

#include <memory>

#include "arm_models/jagodnik2010_arm.h"
#include "muscles/mclean2003_muscle.h"
#include "muscles/muscle_registry.h"
#include "muscles/recruitment_curve.h"

using namespace fesarm;
using Catch::Matchers::Contains;

namespace {
MuscleParameters brachialis() { return {"brachialis", 700.0, 0.0858, 0.0535}; }  // Table 2
}  // namespace

TEST_CASE("recruitment curve: threshold, exponent and clipping", "[muscle][recruitment]") {
  const RecruitmentCurve identity;
  CHECK(identity.is_identity());
  CHECK(identity(0.37) == 0.37);
  CHECK(identity(-0.2) == 0.0);
  CHECK(identity(1.4) == 1.0);

  const RecruitmentCurve th{0.2, 1.0};
  CHECK_FALSE(th.is_identity());
  CHECK(th(0.1) == 0.0);
  CHECK(th(0.2) == 0.0);
  CHECK(th(0.6) == Approx(0.5).epsilon(1e-15));
  CHECK(th(1.0) == Approx(1.0).epsilon(1e-15));

  const RecruitmentCurve sq{0.0, 2.0};
  CHECK(sq(0.5) == Approx(0.25).epsilon(1e-15));
  CHECK(sq(1.0) == 1.0);

  CHECK_THROWS_WITH(validate(RecruitmentCurve{1.0, 1.0}), Contains("threshold"));
  CHECK_THROWS_WITH(validate(RecruitmentCurve{-0.1, 1.0}), Contains("threshold"));
  CHECK_THROWS_WITH(validate(RecruitmentCurve{0.0, 0.0}), Contains("exponent"));
  CHECK_THROWS_WITH(validate(RecruitmentCurve{0.0, std::nan("")}), Contains("exponent"));
}

TEST_CASE("a recruited muscle is the inner model fed the recruited excitation", "[muscle][recruitment]") {
  const McLean2003Muscle plain(brachialis(), McLean2003Constants{});
  const RecruitmentCurve curve{0.1, 1.5};
  const RecruitedMuscle wrapped(std::make_unique<McLean2003Muscle>(brachialis(), McLean2003Constants{}), curve);
  CHECK(wrapped.type_name() == plain.type_name());
  CHECK(wrapped.num_states() == 2);
  const MusclePathState path{0.14, -0.05};
  const double x[2] = {0.3, 0.95};
  for (double u : {0.0, 0.05, 0.1, 0.2, 0.55, 1.0}) {
    double a[2], b[2], ra[2], rb[2];
    wrapped.derivatives(x, u, path, a);
    plain.derivatives(x, curve(u), path, b);
    CHECK(a[0] == b[0]);
    CHECK(a[1] == b[1]);
    wrapped.residual(x, a, u, path, ra);
    plain.residual(x, a, curve(u), path, rb);
    CHECK(ra[0] == rb[0]);
    CHECK(ra[1] == rb[1]);
  }
  // Below the threshold the muscle deactivates exactly as with u = 0 ...
  double below[2], zero[2], above[2];
  wrapped.derivatives(x, 0.08, path, below);
  plain.derivatives(x, 0.0, path, zero);
  CHECK(below[0] == zero[0]);
  CHECK(below[0] < 0.0);
  // ... and above it the activation rises more slowly than without the curve.
  wrapped.derivatives(x, 0.6, path, above);
  double direct[2];
  plain.derivatives(x, 0.6, path, direct);
  CHECK(above[0] > 0.0);
  CHECK(above[0] < direct[0]);
  // Everything that does not involve the excitation is the inner model's.
  CHECK(wrapped.force_N(x, path) == plain.force_N(x, path));
  CHECK(wrapped.force_length_derivative_N_per_m(x, path) == plain.force_length_derivative_N_per_m(x, path));
  CHECK_THROWS_WITH(RecruitedMuscle(nullptr, curve), Contains("needs a muscle model"));
}

TEST_CASE("the Jagodnik arm wraps its muscles only when a curve is set", "[muscle][recruitment]") {
  MuscleRegistry reg;
  register_builtin_muscles(reg);
  Jagodnik2010ArmOptions o;
  const ModelSpec plain = make_jagodnik2010_arm(o, reg);
  CHECK(dynamic_cast<const RecruitedMuscle*>(plain.muscles[0].muscle.get()) == nullptr);
  CHECK(plain.parameters.count("recruitment.threshold") == 0);
  o.recruitment = {0.03, 1.0};
  const ModelSpec with = make_jagodnik2010_arm(o, reg);
  for (const auto& m : with.muscles) {
    const auto* r = dynamic_cast<const RecruitedMuscle*>(m.muscle.get());
    REQUIRE(r != nullptr);
    CHECK(r->curve().threshold == 0.03);
  }
  CHECK(with.parameters.at("recruitment.threshold") == 0.03);
  o.recruitment = {1.2, 1.0};
  CHECK_THROWS_WITH(make_jagodnik2010_arm(o, reg), Contains("threshold"));
}
