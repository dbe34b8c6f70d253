// The LTI gust-response model: transfer-function realization, frequency response, and the exact
// zero-/first-order-hold discretization against the continuous response to steps and sinusoids.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <complex>
#include <numbers>
#include <vector>

#include "gustmc/error.hpp"
#include "gustmc/kernels/lti_kernel.hpp"
#include "gustmc/linear_response.hpp"
#include "gustmc/rigid_aircraft.hpp"

using namespace gustmc;

namespace {

// Simulates the discrete model on one input history with the kernel, one realization.
std::vector<double> simulate(const DiscreteStateSpace& d, const std::vector<float>& g) {
  const kernels::LtiMatrices m{d.n_states, d.n_inputs, d.n_outputs, d.Phi.data(),
                               d.Gamma0.data(), d.Gamma1.data(), d.C.data(), d.D.data()};
  std::vector<float> y(g.size());
  const float* in[] = {g.data()};
  float* out[] = {y.data()};
  std::vector<double> x(static_cast<std::size_t>(d.n_states), 0.0), next(x.size());
  kernels::lti_response(m, in, out, static_cast<std::int64_t>(g.size()), 1, 0, 1, x.data(), next.data());
  return {y.begin(), y.end()};
}

// Second-order response omega_n^2 / (s^2 + 2 zeta omega_n s + omega_n^2) (a short-period-like mode).
ContinuousStateSpace second_order(double wn, double zeta) {
  return ContinuousStateSpace::from_transfer_function({wn * wn}, {1.0, 2 * zeta * wn, wn * wn}, "w",
                                                      "y");
}

}  // namespace

TEST(LinearResponse, TransferFunctionRealization) {
  // (s + 3) / (2 s^2 + 4 s + 10) evaluated directly and through the state space.
  const auto sys = ContinuousStateSpace::from_transfer_function({1.0, 3.0}, {2.0, 4.0, 10.0}, "w", "y");
  for (double w : {0.0, 0.3, 1.0, 2.2, 10.0}) {
    const std::complex<double> s(0.0, w);
    const std::complex<double> h = (s + 3.0) / (2.0 * s * s + 4.0 * s + 10.0);
    EXPECT_NEAR(std::abs(sys.frequency_response(0, 0, w) - h), 0.0, 1e-14) << w;
  }
  // Proper (deg num = deg den): the feed-through D.
  const auto p = ContinuousStateSpace::from_transfer_function({2.0, 1.0}, {1.0, 4.0}, "w", "y");
  EXPECT_NEAR(std::abs(p.frequency_response(0, 0, 1e9) - 2.0), 0.0, 1e-8);
}

TEST(LinearResponse, StepResponseIsExact) {
  // First order tau y' + y = g: y(t) = 1 - exp(-t / tau) for a unit step; both holds are exact
  // for a step that starts at t = 0 (the input is constant between samples).
  const double tau = 0.7, dt = 0.05;
  const auto sys = ContinuousStateSpace::from_transfer_function({1.0}, {tau, 1.0}, "w", "y");
  for (InputHold hold : {InputHold::zero_order, InputHold::first_order}) {
    const auto y = simulate(discretize(sys, dt, hold), std::vector<float>(400, 1.0f));
    for (std::size_t k = 0; k < y.size(); ++k)
      EXPECT_NEAR(y[k], 1.0 - std::exp(-double(k) * dt / tau), 1e-6) << k;  // float output
  }
  // Second order, underdamped: the classical step response.
  const double wn = 3.0, z = 0.4, wd = wn * std::sqrt(1 - z * z);
  const auto y = simulate(discretize(second_order(wn, z), dt, InputHold::zero_order),
                          std::vector<float>(400, 1.0f));
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double t = double(k) * dt;
    const double ref = 1 - std::exp(-z * wn * t) * (std::cos(wd * t) + z / std::sqrt(1 - z * z) * std::sin(wd * t));
    EXPECT_NEAR(y[k], ref, 2e-6) << k;
  }
}

TEST(LinearResponse, SinusoidResponseConvergesAtSecondOrder) {
  // Steady state of a sinusoid through the second-order mode: |H| sin(omega t + arg H). The
  // first-order hold interpolates the input linearly: its error is O((omega dt)^2), so halving dt
  // divides it by ~4; the zero-order hold is first order (a half-step delay).
  const double wn = 3.0, z = 0.4, om = 2.5;
  const auto sys = second_order(wn, z);
  const std::complex<double> H = sys.frequency_response(0, 0, om);
  auto max_error = [&](double dt, InputHold hold) {
    const int n = static_cast<int>(40.0 / dt);
    std::vector<float> g(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) g[static_cast<std::size_t>(k)] = static_cast<float>(std::sin(om * k * dt));
    const auto y = simulate(discretize(sys, dt, hold), g);
    double e = 0;
    for (int k = n / 2; k < n; ++k)  // after the transient (exp(-z wn t) < 1e-10)
      e = std::max(e, std::abs(y[static_cast<std::size_t>(k)] - std::abs(H) * std::sin(om * k * dt + std::arg(H))));
    return e;
  };
  const double e1 = max_error(0.04, InputHold::first_order), e2 = max_error(0.02, InputHold::first_order);
  EXPECT_LT(e1, 0.1 * std::pow(om * 0.04, 2) * std::abs(H));
  EXPECT_GT(e1 / e2, 3.5);
  EXPECT_LT(e1 / e2, 4.5);
  const double z1 = max_error(0.04, InputHold::zero_order), z2 = max_error(0.02, InputHold::zero_order);
  EXPECT_GT(z1 / z2, 1.8);
  EXPECT_LT(z1 / z2, 2.2);
  EXPECT_GT(z1, 10 * e1);
}

TEST(LinearResponse, RejectsBadModels) {
  auto sys = second_order(3.0, 0.4);
  EXPECT_THROW(discretize(sys, 0.0), Error);
  sys.A[0] = std::nan("");
  EXPECT_THROW(sys.validate(), Error);
  auto unstable = ContinuousStateSpace::from_transfer_function({1.0}, {1.0, -1.0}, "w", "y");
  try {
    unstable.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "loads.model.A");
  }
  auto wrong = second_order(3.0, 0.4);
  wrong.B.pop_back();
  EXPECT_THROW(wrong.validate(), Error);
  EXPECT_THROW(ContinuousStateSpace::from_transfer_function({1, 2, 3}, {1, 2}, "w", "y"), Error);
}

// The modal evaluation of H(j omega) agrees with the LU solve to rounding on the example airplane
// (4 states, complex short-period pair, two real Kussner lags), and a defective A (a double pole
// with one eigenvector) falls back to the LU path.
TEST(LinearResponse, ModalFrequencyResponseMatchesLuSolve) {
  const ContinuousStateSpace sys = plunge_pitch_gust_model(RigidAircraft::boeing_747_condition_5(),
                                                           500.0, isa_density_slug_ft3(5000.0));
  const FrequencyResponse H(sys);
  EXPECT_TRUE(H.modal());
  for (int out = 0; out < 2; ++out)
    for (double w = 1e-3; w < 1e3; w *= 1.37) {
      const std::complex<double> a = H(out, 0, w), b = sys.frequency_response(out, 0, w);
      EXPECT_LE(std::abs(a - b), 1e-11 * std::abs(b) + 1e-300) << out << " " << w;
    }
  ContinuousStateSpace jordan = ContinuousStateSpace::from_transfer_function({1.0}, {1.0, 2.0, 1.0}, "w", "y");
  const FrequencyResponse J(jordan);
  EXPECT_FALSE(J.modal());
  for (double w : {0.0, 0.5, 1.0, 10.0})
    EXPECT_NEAR(std::abs(J(0, 0, w)), 1.0 / (1.0 + w * w), 1e-14);
}

#include <random>

#include "gustmc/kernels/lti_group.hpp"

namespace {

// The register form of the loads response (kernels::lti_group, 16 lanes, 1 ... 8 states) on every
// arch this CPU runs gives lti_response's bits: outputs and final state, for random models with
// 1 ... 3 inputs and 3 outputs, two groups of a 32-wide block; 9 states are left to lti_response.
TEST(LinearResponse, RegisterGroupKernelGivesTheLoopKernelBits) {
  using namespace gustmc::kernels;
  std::mt19937 rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  constexpr std::int64_t ld = 32, n_samples = 300;
  for (int n = 1; n <= 8; ++n)
    for (int m = 1; m <= 3; ++m) {
      const int p = 3;
      std::vector<double> Phi(std::size_t(n * n)), G0(std::size_t(n * m)), G1(G0.size()),
          C(std::size_t(p * n)), D(std::size_t(p * m));
      for (double& v : Phi) v = 0.3 * normal(rng) / n;
      for (auto* vec : {&G0, &G1, &C, &D})
        for (double& v : *vec) v = normal(rng);
      const LtiMatrices s{n, m, p, Phi.data(), G0.data(), G1.data(), C.data(), D.data()};
      ASSERT_TRUE(lti_group_supported(s));
      std::vector<std::vector<float>> g(std::size_t(m), std::vector<float>(std::size_t(n_samples * ld)));
      for (auto& gi : g)
        for (float& v : gi) v = float(normal(rng));
      std::vector<const float*> in;
      for (auto& gi : g) in.push_back(gi.data());
      auto outputs = [&] {
        return std::vector<std::vector<float>>(std::size_t(p), std::vector<float>(std::size_t(n_samples * ld)));
      };
      auto ref = outputs();
      std::vector<float*> ref_out;
      for (auto& o : ref) ref_out.push_back(o.data());
      std::vector<double> x_ref(std::size_t(n * ld)), next(x_ref.size());
      for (double& v : x_ref) v = normal(rng);
      const std::vector<double> x0 = x_ref;
      lti_response(s, in.data(), ref_out.data(), n_samples, ld, 0, ld, x_ref.data(), next.data());
      for (CpuArch arch : {CpuArch::sse2, CpuArch::avx2, CpuArch::avx512}) {
        if (!cpu_arch_available(arch)) continue;
        SCOPED_TRACE(testing::Message() << "arch " << int(arch) << " n " << n << " m " << m);
        auto got = outputs();
        std::vector<double> x = x0;
        for (std::int64_t q = 0; q < ld; q += 16) {
          std::vector<const float*> gin;
          std::vector<float*> gout;
          for (auto* pin : in) gin.push_back(pin + q);
          for (auto& o : got) gout.push_back(o.data() + q);
          LtiGroupArgs a;
          a.s = &s;
          a.in = gin.data();
          a.out = gout.data();
          a.n_samples = n_samples;
          a.ld = ld;
          a.x = x.data() + q;
          a.x_ld = ld;
          lti_group(arch, a);
        }
        for (int i = 0; i < p; ++i)
          ASSERT_EQ(0, std::memcmp(got[std::size_t(i)].data(), ref[std::size_t(i)].data(),
                                   std::size_t(n_samples * ld) * sizeof(float)))
              << "output " << i;
        ASSERT_EQ(x, x_ref);
      }
    }
  std::vector<double> big(81);
  const LtiMatrices nine{9, 1, 1, big.data(), big.data(), big.data(), big.data(), big.data()};
  EXPECT_FALSE(lti_group_supported(nine));
}

}  // namespace
