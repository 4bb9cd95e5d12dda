// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsion-detectability's labels and number formats, shared by the tables and the figure.

#include <string>

#include "study.hpp"

namespace torsion::detectability {

std::string fmt(const char* f, double a);  // one printf conversion of a
std::string hz_label(double hz);           // 80M, 10k, 500
// "R5000/80M", with "/10ns" for the edge jitter when with_jitter.
std::string encoder_label(const EncoderCase& e, bool with_jitter);
std::string spall_label(const SpallCase& sp);  // "length x depth" in mm

}  // namespace torsion::detectability
