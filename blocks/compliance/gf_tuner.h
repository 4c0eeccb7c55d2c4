// GfTuner: the automated search for the reference model's force gain G_f (paper 003, section 4.2,
// Fig 5): start sensitive (large G_f), lower G_f slowly while the finger presses the object, and
// freeze it once the contact force reaches the permitted level F_L2.
#pragma once

#include <limits>

#include "framework/leaf_system.h"

namespace handsim {

struct GfTunerSettings {
  /// Initial G_f [m/(N*s^2)]. The paper does not give it (its tuned values are 8.3-10 in its own
  /// units); 20 is a chosen "significantly large" start.
  double initial_G_f = 20;
  double F_L1 = 0.02165;  ///< [N] level that starts the tuning (0.005 V at 4.33 N/V; chosen)
  double F_L2 = 0.0866;   ///< [N] level that freezes G_f (0.02 V at 4.33 N/V, case 5 of the paper)
  int samples_above_F_L1 = 5;  ///< N: consecutive samples with f_s > F_L1 before G_f decreases
  double decay = 0.9999;       ///< per-sample factor of G_f while decreasing, in (0, 1]
  double period = 1e-3;        ///< sample period [s] (the paper's loops run at 1 kHz)
  /// [s]: the tuning phase ends here and G_f is frozen from this time on, whatever the force
  /// (section 5.4: tuning in the first 40 s, then the fixed-G_f grasp). Infinite: no end, and
  /// no parameter is declared for it.
  double tuning_end = std::numeric_limits<double>::infinity();
};

class GfTuner final : public LeafSystem {
 public:
  /// Input "f_s" [N] (size 1; the compressive contact force, as VirtualReferenceModel's input).
  /// Outputs "G_f" [m/(N*s^2)] and "frozen" (0 or 1), both held discrete state, so they do not
  /// depend on the input directly. Parameters "initial_G_f" [m/(N*s^2)] (> 0), "F_L1" [N],
  /// "F_L2" [N] (>= 0), "decay" [1] (in (0, 1]); with a finite settings.tuning_end also
  /// "tuning_end" [s] [0, inf); N and the period are structural.
  ///
  /// Discrete state [G_f, count, frozen] starts at [initial_G_f, 0, 0] (set at initialization,
  /// so a changed parameter takes effect). At each sample t = k T, with f = f_s(k T):
  ///   - frozen, or t >= tuning_end: nothing changes any more (frozen = 1 from then on);
  ///   - f > F_L2: frozen = 1 and G_f keeps the value it had before this sample;
  ///   - otherwise count = (f > F_L1) ? min(count + 1, N) : 0 (a dip to <= F_L1 restarts the
  ///     count), and if count == N: G_f = decay * G_f (a multiplicative decrease: G_f stays > 0
  ///     and falls by the same fraction per sample).
  /// So the first decrease happens at the N-th consecutive sample above F_L1, and G_f freezes at
  /// the first sample that sees f_s above F_L2.
  explicit GfTuner(const GfTunerSettings& settings = {});

  double period() const { return period_; }
  int samples_above_F_L1() const { return n_; }
  static constexpr int kGfState = 0;
  static constexpr int kCountState = 1;
  static constexpr int kFrozenState = 2;

 private:
  void Initialize(const Context& context, DiscreteValues* next) const;
  void Update(const Context& context, DiscreteValues* next) const;
  void CalcGf(const Context& context, VectorView y) const;
  void CalcFrozen(const Context& context, VectorView y) const;

  double period_;
  int n_;
  ParameterIndex initial_g_f_, f_l1_, f_l2_, decay_, tuning_end_;
};

}  // namespace handsim
