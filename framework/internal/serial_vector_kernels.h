// Engine-internal: compiled-for-speed kernels for the SUNDIALS serial N_Vector operations that
// the integrators call on every step. Debian's SUNDIALS 6.4 libraries are built without
// optimisation (each element of N_VLinearSum goes through the stack), which made the vector
// arithmetic of a 1 kHz fixed-step run cost as much as a plant's derivatives. The kernels compute
// the same thing element by element as the library's, in the same order of operations.
#pragma once

#include <nvector/nvector_serial.h>

namespace handsim {

/// Replaces the hot operations of the serial vector `v` (and of every clone made from it
/// afterwards: SUNDIALS copies the operation table on clone) by handsim's kernels, and enables
/// the fused linear combination and scale-add-multi operations.
void UseFastSerialKernels(N_Vector v);

}  // namespace handsim
