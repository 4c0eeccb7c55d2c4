#include "plants/door/handle_in_palm_frame.h"

#include <cmath>
#include <string>

namespace handsim {

HandleInPalmFrame::HandleInPalmFrame(const HandleInPalmFrameOptions& o)
    : centre_(o.bar_centre), try_duration_(o.stroke.try_duration) {
  const PalmStroke& p = o.stroke;
  if (!(p.speed > 0) || !(p.stroke > 0) || !(p.settle >= 0) ||
      !(p.try_duration > p.settle + p.stroke / p.speed) || !std::isfinite(p.try_duration))
    throw DiagramError(
        "HandleInPalmFrame: option 'stroke' must have speed > 0, stroke > 0, "
        "settle >= 0 and try_duration > settle + stroke / speed");
  speed_ = DeclarePositiveParameter("pull_speed", p.speed, "m/s", "the arm's pulling speed");
  stroke_ = DeclarePositiveParameter("stroke", p.stroke, "m", "the arm's pull per try");
  settle_ = DeclareNumericParameter("settle_time", p.settle, "s", 0, 100,
                                    "the palm's rest at the start of each try");
  DeclareVectorInputPort("handle", 2);
  DeclareVectorOutputPort("pose", 7, &HandleInPalmFrame::CalcPose);
  DeclareVectorOutputPort("velocity", 6, &HandleInPalmFrame::CalcVelocity);
  DeclareVectorOutputPort("palm", 1, &HandleInPalmFrame::CalcPalm, DependsOn::NoInputs());
  DeclareDiscontinuityTimes(&HandleInPalmFrame::NextKink);
}

PalmStroke HandleInPalmFrame::Stroke(const Context& context) const {
  return ReadPalmStroke(context, try_duration_, settle_, speed_, stroke_);
}

void HandleInPalmFrame::CalcPose(const Context& context, VectorView y) const {
  const double x = EvalVectorInput(context, InputPortIndex(0))[0];
  y.head<3>() = centre_;
  y[0] += x - Stroke(context).Travel(context.get_time());
  // A quarter turn about x takes the cylinder's z axis onto -y (the same line).
  y[3] = std::sqrt(0.5);
  y[4] = std::sqrt(0.5);
  y[5] = y[6] = 0;
}

void HandleInPalmFrame::CalcVelocity(const Context& context, VectorView y) const {
  double rate = 0;
  Stroke(context).Travel(context.get_time(), &rate);
  y.setZero();
  y[0] = EvalVectorInput(context, InputPortIndex(0))[1] - rate;
}

void HandleInPalmFrame::CalcPalm(const Context& context, VectorView y) const {
  y[0] = Stroke(context).Travel(context.get_time());
}

double HandleInPalmFrame::NextKink(const Context& context, double t) const {
  return Stroke(context).NextKink(t);
}

}  // namespace handsim
