// Checks on sound files read with libsndfile (sessions' microphones, the builder's recordings).
#pragma once

#include <sndfile.h>

namespace dubravka {

// True when libsndfile reads `sf` as a cut-off file (its header promises more data than the file
// holds): it reads what is there and says so only in its log.
bool sound_file_cut_off(SNDFILE* sf);

}  // namespace dubravka
