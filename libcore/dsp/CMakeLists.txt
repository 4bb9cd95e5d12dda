# SPDX-License-Identifier: Apache-2.0
# Owned by the dsp part: torsion_core_module(dsp <sources>) and its PUBLIC dependencies.
torsion_core_module(dsp
  status.cpp fft.cpp statistics.cpp fir.cpp linear_prediction.cpp med.cpp
  envelope.cpp spectrum.cpp kurtogram.cpp conditioning.cpp
  cepstrum_whitening.cpp)
# FFTW only: the small linear solves (Levinson, MED's L x L Cholesky) are written out, allocation-free.
target_link_libraries(torsion_dsp PUBLIC PkgConfig::FFTW3 PkgConfig::FFTW3F)
# The FIR/correlation kernels carry `omp simd` reductions (float products, reassociated sums);
# -fopenmp-simd honours them without bringing in the OpenMP runtime.
target_compile_options(torsion_dsp PRIVATE -fopenmp-simd)
