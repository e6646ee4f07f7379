#pragma once
// Thin FFTW3 wrapper for the complex 1-D transforms the registrars need (docs/method.md §3.4).
// Plans are created once per size under a mutex (FFTW's planner is not thread-safe) and executed
// with the thread-safe new-array interface, so these functions may be called from any thread.
#include <vector>

#include "fdaqc/core/types.h"

namespace fdaqc {

/// X[f] = Σ_m x[m] e^{-2πi fm/N} (unnormalised). Throws InputError for an empty input.
std::vector<Complex> fft_forward(const std::vector<Complex>& x);
/// x[m] = (1/N) Σ_f X[f] e^{+2πi fm/N} (normalised, so fft_inverse(fft_forward(x)) = x).
std::vector<Complex> fft_inverse(const std::vector<Complex>& x);

}  // namespace fdaqc
