// When do Beal's difference equations stop being good enough? For u (Eq. 35), w (Eqs. 38-39) and
// p (Eq. 44) at L = 1750 ft, b = 100 ft and Dx = 1 ... 1000 ft, the closed-form second-order
// statistics of each recursion (stationary covariance by the discrete Lyapunov equation, spectrum
// from its transfer function; no sampling noise) against the spec process sampled at the same Dx
// (the `exact` filter, whose autocovariance is the analytic R(k Dx) at every lag):
//   var      sigma^2 of the recursion / sigma^2 of the spec
//   R(L)     error of the autocorrelation at the lag nearest L (u, w) or L_p = 4b/pi (p), in
//            units of sigma^2
//   Phi@x    recursion's spectrum / spec's sampled spectrum at Omega L = x (Omega L_p for p), and
//            at half the Nyquist frequency pi / (2 Dx)
//   rho1     lag-1 correlation of the recursion, and of the spec process sampled at Dx
// A second table: p and the rates q, r (the spec's lags 4b/pi, 3b/pi through Tustin on Beal's w, v
// recursions; exact: the lag appended to the continuous filter) for a small wingspan, b = 30 ft.
// Also the first-order Euler recursion of the MATLAB Discrete block and JSBSim ttMilspec
// (u_i = (1 - Dx/L) u_{i-1} + sqrt(2 Dx / L) sigma eta) for u, for comparison.
// Output: a Markdown table (docs/methods.md, "When are Beal's filters good enough").
#include <cmath>
#include <cstdio>
#include <string>

#include "gustmc/forming_filter.hpp"
#include "gustmc/state_space.hpp"

using namespace gustmc;

namespace {
constexpr double pi = 3.14159265358979323846;

void row(const char* name, const DiscreteSystem& approx, const DiscreteSystem& exact, double scale,
         int out = 0) {
  const double dx = exact.dx_ft;
  const double v_exact = output_autocovariance(exact, out, 0), v_approx = output_autocovariance(approx, out, 0);
  const long k = std::max(1L, std::lround(scale / dx));
  const double r_err = (output_autocovariance(approx, out, k) - output_autocovariance(exact, out, k)) / v_exact;
  auto ratio = [&](double omega) {
    return omega * dx >= pi ? NAN : output_psd(approx, out, omega) / output_psd(exact, out, omega);
  };
  std::printf("| %s | %g | %.3g | %.6f | %+.2e (lag %ld) | %.4f | %.4f | %.4f | %.4f | %+.3f | %+.3f |\n",
              name, dx, dx / scale, v_approx / v_exact, r_err, k, ratio(0.1 / scale), ratio(1.0 / scale),
              ratio(10.0 / scale), ratio(0.5 * pi / dx), output_autocovariance(approx, out, 1) / v_approx,
              output_autocovariance(exact, out, 1) / v_exact);
}

DiscreteSystem euler_u(double sigma, double L, double dx) {
  DiscreteSystem d{Matrix(1, 1), Matrix(1, 1), Matrix(1, 1), dx};
  d.Phi(0, 0) = 1 - dx / L;
  d.Gamma(0, 0) = std::sqrt(2 * dx / L) * sigma;
  d.C(0, 0) = 1;
  return d;
}
}  // namespace

int main() {
  const double sigma = 1.0, L = 1750.0, b = 100.0, Lp = 4 * b / pi;
  std::printf("L = %g ft, b = %g ft (L_p = 4b/pi = %.1f ft), sigma = 1\n\n", L, b, Lp);
  const char* head = "| recursion | Dx ft | Dx/L | var | R(L) error | Phi@0.1 | Phi@1 | Phi@10 | Phi@Nyq/2 | rho1 | rho1 spec |\n"
                     "|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::fputs(head, stdout);
  for (double dx : {1.0, 10.0, 100.0, 500.0, 1000.0}) {
    const auto eu = discretize_exact(dryden_longitudinal_filter(sigma, L), dx);
    row("Beal u (Eq. 35)", beal_longitudinal(sigma, L, dx), eu, L);
    row("Euler u (MATLAB Discrete, JSBSim)", euler_u(sigma, L, dx), eu, L);
    row("Beal w (Eqs. 38-39)", beal_lateral(sigma, L, dx), discretize_exact(dryden_lateral_filter(sigma, L), dx), L);
    row("Beal p (Eq. 44)", beal_roll(sigma, L, b, dx), discretize_exact(roll_filter(sigma, L, b), dx), Lp);
  }
  std::printf("\n`exact` (Van Loan) has var = 1, R error = 0 and Phi ratio = 1 in every row by construction "
              "(its discrete autocovariance is R(k Dx)); nan: frequency above Nyquist.\n");

  // p, q and r for a small wingspan: the lags of H_q = s / (1 + 4b/(pi V) s) and H_r (3b/pi).
  const double b2 = 30.0, Tq = 4 * b2 / pi, Tr = 3 * b2 / pi;
  std::printf("\nL = %g ft, b = %g ft (q lag 4b/pi = %.1f ft, r lag 3b/pi = %.1f ft; Dx/L column: Dx / lag)\n\n",
              L, b2, Tq, Tr);
  std::fputs(head, stdout);
  for (double dx : {10.0, 100.0, 500.0}) {
    row("Beal p (Eq. 44)", beal_roll(sigma, L, b2, dx), discretize_exact(roll_filter(sigma, L, b2), dx), 4 * b2 / pi);
    const DiscreteSystem lateral = beal_lateral(sigma, L, dx);
    row("Beal q (Eqs. 38-39, Tustin lag)", with_tustin_rate_lag(lateral, Tq, 1.0),
        discretize_exact(with_rate_lag(dryden_lateral_filter(sigma, L), 0, Tq, 1.0), dx), Tq, 1);
    row("Beal r (Eqs. 38-39, Tustin lag)", with_tustin_rate_lag(lateral, Tr, -1.0),
        discretize_exact(with_rate_lag(dryden_lateral_filter(sigma, L), 0, Tr, -1.0), dx), Tr, 1);
  }
  return 0;
}
