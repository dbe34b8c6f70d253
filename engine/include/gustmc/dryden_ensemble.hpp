// The Dryden generator as an EnsembleGenerator (generator.hpp): band-limited white noise through
// the forming filters of forming_filter.hpp, realizations in SIMD lanes, the recursion along x.
// Built once from DrydenEnsembleConfig (all validation happens here), then generate() is const,
// allocates nothing, and realization r is the same bits whatever `first`, `count`, the chunking or
// the thread count.
#pragma once
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gustmc/dryden_plan.hpp"
#include "gustmc/generator.hpp"
#include "gustmc/kernels/cpu_arch.hpp"
#include "gustmc/kernels/dryden_kernel.hpp"

namespace gustmc {

struct DrydenEnsembleConfig {
  TurbulenceParameters turbulence{};  ///< from turbulence_parameters(); model picks the spectra
  std::vector<Component> components{Component::u, Component::v, Component::w};
  DrydenFilter filter = DrydenFilter::exact;     ///< "beal" | "exact" | "vk-rational"
  RateMethod rate_method = RateMethod::differences;  ///< q, r: "differences" | "filter"
  RateSigns signs = RateSigns::plus_q_minus_r;   ///< "+q-r" | "+q+r" | "-q+r"
  TailArms tail{};                                ///< for q, r by differences
  /// Step along the path: dx_ft directly, or dt_s with turbulence.airspeed_fps (dx = V dt).
  double dx_ft = std::nan("");
  double dt_s = std::nan("");
  std::int64_t n_samples = 0;
  std::string precision = "float32";  ///< only float32 (the EnsembleGenerator output type)
  std::optional<kernels::CpuArch> arch;  ///< default: kernels::default_cpu_arch()
};

/// The accepted filter names: {"beal", "exact", "vk-rational"}.
std::vector<std::string> dryden_filter_names();

/// The float coefficients the Dryden kernel body runs on (CPU lanes and CUDA threads alike) for one
/// channel plan; throws Error(invalid_input, "generator.filter") for an order the body lacks.
kernels::DrydenChannelCoeffs dryden_channel_coefficients(const DrydenChannelPlan& channel);

/// The kernel arguments of one channel over columns [column_begin, column_end) of a [sample][ld]
/// buffer whose column 0 is realization `first`: the plan's part (delay, rate, pre-roll) and the
/// run's; the caller sets out_main / out_rate (host or device buffers).
kernels::DrydenChannelArgs dryden_channel_args(const DrydenChannelPlan& channel,
                                               const kernels::DrydenChannelCoeffs& coeffs,
                                               std::int64_t n_samples, std::int64_t ld,
                                               std::uint64_t seed, std::uint64_t first,
                                               std::int64_t column_begin, std::int64_t column_end);

class DrydenEnsemble : public EnsembleGenerator {
 public:
  explicit DrydenEnsemble(const DrydenEnsembleConfig& config);

  std::vector<Component> components() const override { return model_.components; }
  /// One per channel: its main output (where stored) and its rate (q on w, r on v).
  std::vector<std::vector<Component>> component_groups() const override;
  bool generates_pieces() const override { return true; }
  /// Channel by channel, each in pieces: the filter state and delay ring carried between them.
  void generate_pieces(std::uint64_t seed, std::uint64_t first, std::int64_t count,
                       const BatchView<float>& out, std::int64_t piece, const PieceDone& done) const override;
  std::int64_t samples() const override { return n_samples_; }
  double dx_ft() const override { return dx_ft_; }
  int lane_multiple() const override { return lanes_; }
  std::string method() const override;   ///< "dryden-beal", "dryden-exact", "dryden-vk-rational"
  std::string backend() const override;  ///< "cpu-avx512", "cpu-avx2", "cpu-sse2"
  void generate(std::uint64_t seed, std::uint64_t first_realization, std::int64_t count,
                const BatchView<float>& out) const override;
  std::vector<Attribute> attributes() const override;

  const std::vector<DrydenChannelPlan>& channels() const noexcept { return channels_; }
  const DrydenModel& model() const noexcept { return model_; }

 private:
  /// Checks count, ld and rows of `out`; the count padded to whole lane vectors.
  std::int64_t checked_columns(std::int64_t count, const BatchView<float>& out, std::int64_t rows) const;
  /// Per channel: whether `out` requests it (all its outputs have buffers; half a channel throws).
  std::vector<char> channels_to_run(const BatchView<float>& out) const;
  DrydenModel model_;
  double dx_ft_ = 0;
  std::int64_t n_samples_ = 0;
  kernels::CpuArch arch_;
  int lanes_ = 1;
  std::vector<DrydenChannelPlan> channels_;
  std::vector<kernels::DrydenChannelCoeffs> coeffs_;
};

}  // namespace gustmc
