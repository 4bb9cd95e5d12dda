# SPDX-License-Identifier: Apache-2.0
torsion_add_gtest(test_dsp_fft_statistics SOURCES test_fft_statistics.cpp LIBS torsion::dsp LABELS dsp)
torsion_add_gtest(test_dsp_linear_prediction SOURCES test_linear_prediction.cpp LIBS torsion::dsp LABELS dsp)
torsion_add_gtest(test_dsp_med SOURCES test_med.cpp LIBS torsion::dsp LABELS dsp)
torsion_add_gtest(test_dsp_envelope_spectrum SOURCES test_envelope_spectrum.cpp LIBS torsion::dsp LABELS dsp)
torsion_add_gtest(test_dsp_kurtogram SOURCES test_kurtogram.cpp LIBS torsion::dsp LABELS dsp)
torsion_add_gtest(test_dsp_cepstrum_whitening SOURCES test_cepstrum_whitening.cpp LIBS torsion::dsp LABELS dsp)
torsion_add_gtest(test_dsp_no_allocation SOURCES test_no_allocation.cpp LIBS torsion::dsp LABELS dsp)
torsion_add_gtest(test_dsp_conditioning SOURCES test_conditioning.cpp LIBS torsion::dsp LABELS dsp)
