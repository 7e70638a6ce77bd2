#pragma once
// Hesitations as words of the language model that are heard as fillers: "um", "uh", "er", "hmm" and
// "mm" (cmudict's own pronunciations) may come anywhere in an open-vocabulary state's bigram, so a
// visitor's "um" is heard as "um" and dropped like silence, rather than as another word of the model
// ("i'm", "them", "of"). Not pocketsphinx filler words: its n-gram search asserts on a filler of
// ordinary phones ("[UM] AH M") after a word (ngram_search_bp2itor, Debian's 0.8+5prealpha).
#include <string>
#include <vector>

namespace dubravka::asr::detail {

// The hesitation words, lower case as the dictionary has them.
const std::vector<std::string>& hesitation_words();

// One of them: a filler (is_filler) whose frames were heard, not left out.
bool is_hesitation(const std::string& w);

}  // namespace dubravka::asr::detail
