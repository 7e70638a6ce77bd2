#pragma once
// `--asr-option NAME=VALUE` (repeatable) on the commands that run the recognizer: asr, eval-dialogue.
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dubravka/asr/recognizer.hpp"

namespace dubravka::app {

// Applies every item in order; on the first bad one prints "<who>: --asr-option: <reason>" and returns
// false (the command exits 2).
inline bool apply_asr_options(asr::RecognizerOptions& options, const std::vector<std::string>& items, const std::string& who) {
  for (const auto& item : items) {
    try {
      asr::set_recognizer_option(options, item);
    } catch (const std::invalid_argument& e) {
      std::cerr << who << ": --asr-option: " << e.what() << "\n";
      return false;
    }
  }
  return true;
}

}  // namespace dubravka::app
