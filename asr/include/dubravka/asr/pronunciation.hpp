#pragma once
// Pronunciations for words the CMU dictionary lacks (place names such as "stradun" or "lovrijenac",
// numbers such as "1667"): first the project's own dictionary (asr/data/dubravka.dict), then
// espeak-ng's letter-to-sound rules mapped onto the CMU phone set.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace dubravka::asr {

// CMU phones ("S T R AA D UW N") for a word, guessed with espeak-ng (en-us). Digits are read as a
// year when they look like one ("1667": sixteen sixty-seven). Empty when nothing can be made of it.
// Thread-safe (espeak-ng itself is not: calls are serialised).
std::string guess_pronunciation(const std::string& word);

// A pronunciation dictionary file: "word PH ON ES" per line, alternatives as "word(2) ...".
// Throws InputError on malformed lines.
std::multimap<std::string, std::string> load_dictionary(const std::filesystem::path& file);

// The project's dictionary shipped with the sources (asr/data/dubravka.dict), or $DUBRAVKA_HOME's.
std::filesystem::path project_dictionary();

}  // namespace dubravka::asr
