// TaskSpaceModelEvaluator: evaluates a finger's TaskSpaceModel (M, V qd, G, r, J, Jdot qd) at the
// plant's (q, qd) and offers the terms on one abstract output. The engine computes an output once
// per state and caches it, so the controllers of one finger that sample at the same instant
// (IsmcTaskController and PostureController, paper 003) share one model evaluation.
#pragma once

#include <memory>

#include "blocks/compliance/task_space_model.h"
#include "framework/leaf_system.h"

namespace handsim {

class TaskSpaceModelEvaluator final : public LeafSystem {
 public:
  /// Inputs "q" (n) [rad] and "qd" (n) [rad/s], n = model->num_dofs(); output "terms"
  /// (abstract TaskSpaceTerms, direct feedthrough of both inputs) = model->Compute(q, qd), read
  /// by controllers with a "model_terms" input (IsmcSettings / PostureSettings::model_terms_input).
  /// No parameters, no state. Throws DiagramError (naming TaskSpaceModelEvaluator) for a null
  /// model or one with 0 or more than kMaxTaskDofs dofs.
  explicit TaskSpaceModelEvaluator(std::shared_ptr<const TaskSpaceModel> model);

  int num_dofs() const { return num_dofs_; }
  const TaskSpaceModel& model() const { return *model_; }

 private:
  void CalcTerms(const Context& context, TaskSpaceTerms* terms) const;

  std::shared_ptr<const TaskSpaceModel> model_;
  int num_dofs_;
};

/// The dof count of `model`, checked: throws DiagramError naming `who` for a null model or one
/// with 0 or more than kMaxTaskDofs dofs (the blocks that take a TaskSpaceModel share this check).
int CheckedNumDofs(const TaskSpaceModel* model, const System& who);

/// For a controller's sample at (q, qd): the terms on its abstract input `terms_input` (a
/// TaskSpaceModelEvaluator's "terms") when that is valid, else `model` evaluated into `*own`.
/// Throws DiagramError naming `who` when the input's terms do not have model.num_dofs() dofs (an
/// evaluator of another finger's model). Allocation-free unless it throws.
const TaskSpaceTerms& SampledModelTerms(const Context& context, InputPortIndex terms_input,
                                        const TaskSpaceModel& model, const DofVector& q,
                                        const DofVector& qd, TaskSpaceTerms* own,
                                        const System& who);

}  // namespace handsim
