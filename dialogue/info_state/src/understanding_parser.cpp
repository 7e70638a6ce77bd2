#include "understanding_parser.hpp"

#include <charconv>
#include <sstream>

#include "text_util.hpp"

namespace dubravka::dialogue {

void read_understanding_attributes(const pugi::xml_node& category, ParserContext& ctx, Category& c) {
  if (auto a = ctx.ext_attribute(category, "id")) {
    c.id = squeeze_spaces(a.value());
    if (c.id.empty() || c.id.find(' ') != std::string::npos) ctx.error(category, "d:id needs one word, e.g. d:id=\"walls.length\"");
  }
  if (auto a = ctx.ext_attribute(category, "fallback")) {
    const std::string v = a.value();
    if (v != "true" && v != "false" && v != "keep") ctx.error(category, "d:fallback='" + v + "' must be true, false or keep");
    c.fallback = v == "true" || v == "keep";
    c.fallback_keeps = v == "keep";
  }
}

bool parse_understanding_child(const pugi::xml_node& child, ParserContext& ctx, Category& c) {
  auto q = ctx.name_of(child);
  if (q.space != Space::Extension || q.local != "example") return false;
  auto text = squeeze_spaces(child.text().get());
  if (normalise_input(text).empty()) {
    ctx.error(child, "empty <d:example>: write a question a visitor would ask");
  } else {
    c.examples.push_back({text, ctx.position(child)});
  }
  return true;
}

// A <d:match> attribute that holds a number from 0 to 1: stored in `out`, or an error naming it.
static void read_fraction(const pugi::xml_node& el, const char* name, ParserContext& ctx, double& out) {
  std::string v = el.attribute(name).value();
  double x = -1;
  auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec != std::errc() || end != v.data() + v.size() || x < 0 || x > 1)
    ctx.error(el, std::string("<d:match ") + name + "> needs a number from 0 to 1, not '" + v + "'");
  else
    out = x;
}

bool parse_understanding_top(const pugi::xml_node& el, ParserContext& ctx, Script& s) {
  auto q = ctx.name_of(el);
  if (q.space != Space::Extension) return false;
  if (q.local == "match") {
    read_fraction(el, "threshold", ctx, s.match_threshold);
    // classifier="0.5": the learned classifier's share of the confidence (0, the default: BM25 alone).
    if (el.attribute("classifier")) read_fraction(el, "classifier", ctx, s.classifier_weight);
    if (el.attribute("decline-margin")) read_fraction(el, "decline-margin", ctx, s.decline_margin);
    if (el.attribute("known-floor")) read_fraction(el, "known-floor", ctx, s.known_floor);
    if (el.attribute("lead-margin")) read_fraction(el, "lead-margin", ctx, s.lead_margin);
    if (auto a = el.attribute("known-share")) {
      std::string k = a.value();
      if (k == "on") s.known_share = Script::KnownShare::On;
      else if (k == "off") s.known_share = Script::KnownShare::Off;
      else if (k == "long-words") s.known_share = Script::KnownShare::LongWords;
      else ctx.error(el, "<d:match known-share> is on, off or long-words, not '" + k + "'");
    }
    return true;
  }
  if (q.local != "synonyms") return false;
  // "cable car, cableway, gondola": comma-separated phrases, the first one stands for all.
  std::vector<std::vector<std::string>> set;
  std::stringstream in(el.text().get());
  for (std::string phrase; std::getline(in, phrase, ',');) {
    auto words = normalise_input(phrase);
    if (!words.empty()) set.push_back(std::move(words));
  }
  if (set.size() < 2) {
    ctx.error(el, "<d:synonyms> needs at least two comma-separated words or phrases");
  } else {
    s.synonyms.push_back(std::move(set));
  }
  return true;
}

}  // namespace dubravka::dialogue
