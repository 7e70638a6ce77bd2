#include "realactor_dialect.hpp"

#include <cctype>

#include "dubravka/realizer/sync_ref.hpp"

namespace dubravka::realizer {
namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}
std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool has(const BehaviourSpec& s, const char* name) { return s.attributes.count(name) != 0; }

// FACS intensities A (trace) to E (maximum) as a BML amount.
void intensity_to_amount(BehaviourSpec& s) {
  if (has(s, "amount") || !has(s, "intensity")) return;
  std::string i = upper(s.attributes["intensity"]);
  if (i.size() == 1 && i[0] >= 'A' && i[0] <= 'E') {
    s.attributes["amount"] = std::to_string((i[0] - 'A' + 1) / 5.0);
  } else if (auto v = parse_number(i)) {
    s.attributes["amount"] = std::to_string(*v);
  }
}

}  // namespace

void normalise_realactor(BehaviourSpec& s, bool realactor_element) {
  if (realactor_element) {
    // ra:face category="expression" type="joy"; ra:body category="gesture" type="bow".
    s.type = s.type == BehaviourType::Gesture ? BehaviourType::Gesture : BehaviourType::FaceLexeme;
    if (!has(s, "lexeme")) s.attributes["lexeme"] = upper(s.attribute("type", s.attribute("category")));
    intensity_to_amount(s);
    return;
  }
  switch (s.type) {
    case BehaviourType::Gesture:
      if (!has(s, "lexeme") && has(s, "type")) s.attributes["lexeme"] = upper(s.attributes["type"]);
      if (!has(s, "mode") && has(s, "hand")) {
        std::string hand = lower(s.attributes["hand"]);
        s.attributes["mode"] = hand == "left" ? "LEFT_HAND" : hand == "both" ? "BOTH_HANDS" : "RIGHT_HAND";
      }
      break;
    case BehaviourType::Head:
      if (has(s, "lexeme")) break;
      if (lower(s.attribute("action")) == "orientation") {
        s.type = BehaviourType::HeadDirectionShift;
        s.attributes["target"] = upper(s.attribute("orientation"));
      } else if (has(s, "rotation")) {
        std::string r = upper(s.attributes["rotation"]);
        s.attributes["lexeme"] = r == "X" ? "NOD" : r == "Y" ? "SHAKE" : r == "Z" ? "TILT" : r;
      }
      break;
    case BehaviourType::Face:
      if (has(s, "lexeme") || !has(s, "type")) break;
      if (lower(s.attributes["type"]) == "facs") {
        s.type = BehaviourType::FaceFacs;
      } else {
        s.type = BehaviourType::FaceLexeme;
        s.attributes["lexeme"] = upper(s.attributes["type"]);
      }
      intensity_to_amount(s);
      break;
    default: break;
  }
}

}  // namespace dubravka::realizer
