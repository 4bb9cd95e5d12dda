// SPDX-License-Identifier: Apache-2.0
#pragma once
// Why libsndfile refused to open a file, in words a user can act on. libsndfile's own texts
// name its internals for some bad headers ("Internal error : SF_INFO struct incomplete." for a
// WAV whose 'fmt ' chunk gives a sample rate of 0), so a WAV's 'fmt ' chunk is read here and
// its impossible values are named; libsndfile's text is kept in brackets.
#include <string>

namespace torsion::signal {

// The reason to show after "<path>: " for a failed sf_open; `libsndfile_text` is sf_strerror(nullptr).
std::string sndfile_open_error(const std::string& path, const std::string& libsndfile_text);

}  // namespace torsion::signal
