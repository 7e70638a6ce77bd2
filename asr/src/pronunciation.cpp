#include "dubravka/asr/pronunciation.hpp"

#include <cctype>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

#include <espeak-ng/speak_lib.h>

#include "dubravka/core/diagnostic.hpp"
#include "dubravka/core/espeak_engine.hpp"
#include "dubravka/core/paths.hpp"

namespace dubravka::asr {
namespace {

// Under core::espeak_engine()'s lock: the synthesizer shares the engine.
bool init_espeak(core::EspeakEngine& engine) {
  if (engine.sample_rate == 0) {
    // The synthesizer's options, whoever comes first: a second espeak_Initialize would reset them.
    const int rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, core::kEspeakBufferMs, nullptr,
                                       espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
    engine.sample_rate = rate > 0 ? rate : -1;
  }
  if (engine.sample_rate < 0) return false;
  if (engine.voice != "en-us") {
    if (espeak_SetVoiceByName("en-us") != EE_OK) {
      engine.voice.clear();
      return false;
    }
    engine.voice = "en-us";  // the synthesizer sees the change and sets its voice again
  }
  return true;
}

// espeak-ng's ASCII phoneme mnemonics (en-us) onto CMU/ARPAbet phones; longest match first.
const std::vector<std::pair<std::string, std::string>>& phone_map() {
  static const std::vector<std::pair<std::string, std::string>> m = {
      {"aI@", "AY ER"}, {"aU@", "AW ER"}, {"i@3", "IY ER"},
      {"A:", "AA"}, {"A@", "AA R"}, {"aI", "AY"}, {"aU", "AW"}, {"a#", "AH"}, {"@L", "AH L"}, {"@r", "ER"}, {"3:", "ER"},
      {"e@", "EH R"}, {"eI", "EY"}, {"i:", "IY"}, {"I#", "IH"}, {"I2", "IH"}, {"i@", "IH R"}, {"o@", "AO R"}, {"O:", "AO"},
      {"O@", "AO R"}, {"oU", "OW"}, {"OI", "OY"}, {"u:", "UW"}, {"U@", "UH R"}, {"tS", "CH"}, {"dZ", "JH"}, {"t#", "T"},
      {"n-", "N"}, {"l-", "L"}, {"r-", "R"}, {"@2", "AH"}, {"@5", "AH"}, {"a", "AE"}, {"@", "AH"}, {"3", "ER"}, {"E", "EH"}, {"i", "IY"},
      {"I", "IH"}, {"O", "AO"}, {"U", "UH"}, {"V", "AH"}, {"0", "AA"}, {"u", "UW"}, {"o", "OW"}, {"e", "EH"},
      {"p", "P"}, {"b", "B"}, {"t", "T"}, {"d", "D"}, {"k", "K"}, {"g", "G"}, {"f", "F"}, {"v", "V"}, {"T", "TH"}, {"D", "DH"},
      {"s", "S"}, {"z", "Z"}, {"S", "SH"}, {"Z", "ZH"}, {"h", "HH"}, {"m", "M"}, {"n", "N"}, {"N", "NG"}, {"l", "L"},
      {"r", "R"}, {"w", "W"}, {"j", "Y"}, {"x", "K"}, {"C", "HH"}, {"R", "R"}, {"*", "T"}, {"L", "L"}};
  return m;
}

std::string espeak_phones(const std::string& text) {
  auto& engine = core::espeak_engine();
  std::lock_guard lock(engine.mutex);
  if (!init_espeak(engine)) return "";
  std::string mnemonics;
  const void* ptr = text.c_str();
  while (ptr) {
    const char* p = espeak_TextToPhonemes(&ptr, espeakCHARS_UTF8, '_' << 8);
    if (!p) break;
    if (!mnemonics.empty()) mnemonics += ' ';
    mnemonics += p;
  }
  // Split on the separator and spaces, drop stress and length marks, map each phoneme.
  std::string out;
  std::string token;
  auto flush = [&] {
    std::string t;
    for (char c : token)
      if (c != '\'' && c != ',' && c != '%' && c != '=' && c != '|' && c != ';' && c != '!') t += c;
    token.clear();
    while (!t.empty()) {
      bool matched = false;
      for (auto& [from, to] : phone_map()) {
        if (t.compare(0, from.size(), from) == 0) {
          if (!out.empty()) out += ' ';
          out += to;
          t.erase(0, from.size());
          matched = true;
          break;
        }
      }
      if (!matched) t.erase(0, 1);  // an unknown mark: skip it
    }
  };
  for (char c : mnemonics) {
    if (c == '_' || c == ' ') {
      flush();
    } else {
      token += c;
    }
  }
  flush();
  return out;
}

const char* ones[] = {"", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "eleven", "twelve",
                      "thirteen", "fourteen", "fifteen", "sixteen", "seventeen", "eighteen", "nineteen"};
const char* tens[] = {"", "", "twenty", "thirty", "forty", "fifty", "sixty", "seventy", "eighty", "ninety"};

std::string two_digits(int n) {
  if (n < 20) return ones[n];
  return std::string(tens[n / 10]) + (n % 10 ? std::string(" ") + ones[n % 10] : "");
}

// "1667" -> "sixteen sixty seven"; other numbers are left to espeak.
std::string year_words(const std::string& w) {
  if (w.size() != 4) return "";
  for (char c : w)
    if (!std::isdigit(static_cast<unsigned char>(c))) return "";
  const int n = std::stoi(w);
  if (n < 1100 || n > 2099 || (n >= 2000 && n < 2010)) return "";
  const int hi = n / 100, lo = n % 100;
  if (lo == 0) return two_digits(hi) + " hundred";
  return two_digits(hi) + " " + (lo < 10 ? "oh " + std::string(ones[lo]) : two_digits(lo));
}

}  // namespace

std::string guess_pronunciation(const std::string& word) {
  if (word.empty() || word.size() > 64) return "";
  std::string text = year_words(word);
  if (text.empty()) text = word;
  return espeak_phones(text);
}

std::multimap<std::string, std::string> load_dictionary(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(Diagnostic{file, 0, 0, "cannot open the dictionary"});
  static const std::set<std::string> phones = {"AA", "AE", "AH", "AO", "AW", "AY", "B", "CH", "D", "DH", "EH", "ER", "EY", "F", "G",
                                                "HH", "IH", "IY", "JH", "K", "L", "M", "N", "NG", "OW", "OY", "P", "R", "S", "SH",
                                                "T", "TH", "UH", "UW", "V", "W", "Y", "Z", "ZH"};
  std::multimap<std::string, std::string> out;
  std::vector<Diagnostic> problems;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string word, ph, pron;
    if (!(ls >> word)) continue;
    if (auto paren = word.find('('); paren != std::string::npos) word.resize(paren);
    bool bad = false;
    while (ls >> ph) {
      if (!phones.count(ph)) {
        problems.push_back({file, n, 0, "unknown phone '" + ph + "'"});
        bad = true;
        break;
      }
      pron += (pron.empty() ? "" : " ") + ph;
    }
    if (bad) continue;
    if (pron.empty()) {
      problems.push_back({file, n, 0, "no phones for '" + word + "'"});
      continue;
    }
    out.emplace(word, pron);
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  return out;
}

std::filesystem::path project_dictionary() {
  std::filesystem::path built = DUBRAVKA_ASR_DATA_DIR;
  std::filesystem::path home = project_dir() / "asr" / "data";
  std::error_code ec;
  if (std::filesystem::exists(home / "dubravka.dict", ec)) return home / "dubravka.dict";
  return built / "dubravka.dict";
}

}  // namespace dubravka::asr
