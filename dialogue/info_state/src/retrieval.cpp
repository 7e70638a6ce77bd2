#include "retrieval.hpp"

#include <libstemmer.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <mutex>
#include <string>

#include "dubravka/dialogue/evaluation.hpp"
#include "pattern.hpp"
#include "text_util.hpp"

namespace dubravka::dialogue {
namespace {

// Words that carry no topic in a visitor's question; question words (where, when, how, ...) stay,
// they tell the entrance from the opening hours.
const std::set<std::string, std::less<>> kStopWords = {
    "a", "an", "the", "is", "are", "was", "were", "be", "been", "am", "do", "does", "did", "i", "me", "my",
    "we", "us", "our", "you", "your", "it", "its", "this", "that", "these", "those", "there", "here", "to",
    "of", "in", "on", "at", "for", "and", "or", "so", "please", "um", "uh", "er", "erm", "hmm", "can",
    "could", "would", "will", "may", "might", "should", "shall", "some", "something", "bit", "little",
    "just", "really", "excuse", "sorry", "ok", "okay", "well", "maybe", "wonder", "any", "also", "very",
    "s", "yes", "oh", "now", "then", "like", "want", "know", "need", "let", "mind"};

// How much of a category's score stands without one of its texts holding the input's words together.
constexpr double kTogether = 0.5;

// Words that ask but name nothing: a question made of them alone ("how much?") is not guessed at.
const std::set<std::string, std::less<>> kAskingWords = {"how", "what", "where", "when", "who", "whi", "why", "which",
                                                         "much", "mani", "long", "get", "go", "see"};

struct StemmerDeleter {
  void operator()(sb_stemmer* s) const { sb_stemmer_delete(s); }
};

std::string stem(const std::string& lower) {
  // One Snowball stemmer per thread: a stemmer keeps state between calls.
  thread_local std::unique_ptr<sb_stemmer, StemmerDeleter> stemmer(sb_stemmer_new("english", "UTF_8"));
  if (!stemmer) return lower;
  auto* out = sb_stemmer_stem(stemmer.get(), reinterpret_cast<const sb_symbol*>(lower.data()),
                              static_cast<int>(lower.size()));
  if (!out) return lower;
  return std::string(reinterpret_cast<const char*>(out), static_cast<std::size_t>(sb_stemmer_length(stemmer.get())));
}

// Every word stemmed, stop words kept: the sequence that synonym phrases are matched on, so that
// "how long does the" stays four words and does not become "how long".
std::vector<std::string> stem_all(const std::vector<std::string>& words) {
  std::vector<std::string> out;
  for (auto& w : words) {
    if (is_wildcard(w)) continue;
    auto lower = to_lower(w);
    out.push_back(kStopWords.count(lower) ? "~" + lower : stem(lower));  // "~": a stop word, never a term
  }
  return out;
}

bool is_stop(const std::string& word) { return !word.empty() && word[0] == '~'; }

// Every category that could match now: the current state's and the GlobalState's, whose <that> and
// <topic> fit the conversation so far.
bool reachable(const Category& c, const std::string& state, const std::vector<std::string>& that,
               const std::vector<std::string>& topic) {
  static const std::vector<std::string> undefined = {"UNDEFINED"};
  if (c.trigger != EventKind::Speech || (!c.state.empty() && c.state != state)) return false;
  std::vector<std::string> caps;
  return match_words(c.that, that.empty() ? undefined : that, caps) &&
         match_words(c.topic, topic.empty() ? undefined : topic, caps);
}

// The fixed text of a category that only forwards (<template><srai>TEXT</srai></template>).
std::optional<std::string> forwarded_text(const Category& c) {
  if (c.templates.size() != 1 || c.templates[0].conditional || c.templates[0].body.size() != 1) return std::nullopt;
  auto& n = c.templates[0].body[0];
  if (n.kind != NodeKind::Srai) return std::nullopt;
  std::string text;
  for (auto& child : n.children) {
    if (child.kind != NodeKind::Text) return std::nullopt;
    text += child.text;
  }
  return text;
}

}  // namespace

Retriever::Retriever(const Script& script) : s_(script) {
  for (auto& set : s_.synonyms) {
    std::vector<std::vector<std::string>> phrases;
    for (auto& p : set) phrases.push_back(stem_all(p));
    synonyms_.push_back(std::move(phrases));
  }
  auto n = s_.categories.size();
  destination_.resize(n);
  terms_.resize(n);
  texts_.resize(n);
  candidate_.assign(n, false);
  // Patterns by scope, to follow fixed-text srai as the Graphmaster would (own state first).
  std::map<std::pair<std::string, std::vector<std::string>>, std::size_t> by_pattern;
  for (std::size_t i = 0; i < n; ++i) {
    auto& c = s_.categories[i];
    if (c.trigger == EventKind::Speech && c.that == std::vector<std::string>{"*"}) by_pattern.try_emplace({c.state, c.pattern}, i);
  }
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t at = i;
    for (int hop = 0; hop < 16; ++hop) {
      auto text = forwarded_text(s_.categories[at]);
      if (!text) break;
      auto words = normalise_input(*text);
      auto it = by_pattern.find({s_.categories[at].state, words});
      if (it == by_pattern.end()) it = by_pattern.find({"", words});
      if (it == by_pattern.end() || it->second == at) break;
      at = it->second;
    }
    destination_[i] = at;
    auto& c = s_.categories[i];
    if (c.trigger != EventKind::Speech) continue;
    terms_[i] = terms(c.pattern);
    texts_[i].push_back(terms_[i]);
    for (auto& e : c.examples) {
      auto t = terms(normalise_input(e.text));
      terms_[i].insert(terms_[i].end(), t.begin(), t.end());
      texts_[i].push_back(std::move(t));
    }
    candidate_[i] = !is_broad(c) && (!c.id.empty() || !c.examples.empty());
  }
  class_of_.assign(n, static_cast<std::size_t>(-1));
  std::size_t classes = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (candidate_[i]) class_of_[i] = classes++;
}

const Classifier& Retriever::classifier() const {
  std::call_once(trained_, [this] {
    std::vector<Classifier::Sample> samples;
    std::size_t classes = 0;
    for (std::size_t i = 0; i < s_.categories.size(); ++i) {
      if (candidate_[i]) ++classes;
      auto d = destination_[i];
      if (!candidate_[d]) continue;
      for (auto& text : texts_[i]) samples.push_back({classifier_features(text), class_of_[d]});
    }
    // Engines of the same script train on the same texts: one model each, kept for the next few
    // (every session of the kiosk, every question of eval-dialogue that is no example).
    std::string key = std::to_string(classes);
    for (auto& x : samples) {
      key += '|' + std::to_string(x.label);
      for (auto& f : x.features) key += ' ' + f;
    }
    static std::mutex cache_mutex;
    static std::vector<std::pair<std::string, Classifier>> cache;  // the most recent last
    std::lock_guard lock(cache_mutex);
    auto hit = std::find_if(cache.begin(), cache.end(), [&](auto& e) { return e.first == key; });
    if (hit != cache.end()) {
      classifier_ = hit->second;
      return;
    }
    classifier_.train(samples, classes);
    if (cache.size() >= 4) cache.erase(cache.begin());
    cache.emplace_back(std::move(key), classifier_);
  });
  return classifier_;
}

// The catch-all "*" (no d:fallback) reachable now: it asks again.
std::optional<std::size_t> Retriever::catch_all(const std::string& state, const std::vector<std::string>& that,
                                                const std::vector<std::string>& topic) const {
  for (std::size_t i = 0; i < s_.categories.size(); ++i) {
    auto& c = s_.categories[i];
    if (!c.fallback && c.pattern == std::vector<std::string>{"*"} && reachable(c, state, that, topic)) return i;
  }
  return std::nullopt;
}

Retriever::Routing Retriever::reroute(std::size_t matched, const std::vector<std::string>& input,
                                      const std::string& state, const std::vector<std::string>& that,
                                      const std::vector<std::string>& topic) const {
  auto& m = s_.categories[matched];
  if (!is_broad(m)) {
    // A keyword pattern ("* PHARMACY *") gives way only to a confident decline: "is a pharmacy
    // open tonight" is no question about the old pharmacy (issue 18).
    if (m.trigger != EventKind::Speech || std::none_of(m.pattern.begin(), m.pattern.end(), is_wildcard)) return {};
    auto guess = best(input, state, that, topic);
    if (guess && guess->confidence >= s_.match_threshold && s_.categories[guess->category].id == kDeclineId &&
        s_.categories[destination_[matched]].id != kDeclineId)
      return {guess->category, guess->confidence};
    return {};
  }
  auto ranked = rank(input, state, that, topic);
  auto guess = ranked.empty() ? std::nullopt : std::optional<Guess>(ranked.front());
  Routing r{std::nullopt, guess ? guess->confidence : 0.0};
  // A tour answer only a little surer than a decline is not given: the visitor may be asking
  // about something else that shares a tour word (issue 18: never a topic for out of scope).
  const bool near_decline =
      guess && s_.decline_margin > 0 && s_.categories[guess->category].id != kDeclineId &&
      std::any_of(ranked.begin(), ranked.end(), [&](const Guess& g) {
        return s_.categories[g.category].id == kDeclineId && g.confidence > guess->confidence - s_.decline_margin;
      });
  // Two answers nearly as sure: asking again beats a coin toss between them (match12).
  const bool close_second =
      guess && s_.lead_margin > 0 && std::any_of(ranked.begin(), ranked.end(), [&](const Guess& g) {
        return answer_of(g.category) != answer_of(guess->category) && g.confidence > guess->confidence - s_.lead_margin;
      });
  if (near_decline || (close_second && guess->confidence >= s_.match_threshold)) {
    if (m.fallback_keeps) return r;  // "yes" and a doubtful wish: still a yes
    r.category = catch_all(state, that, topic);
    if (r.category == matched) r.category.reset();
  } else if (guess && guess->confidence >= s_.match_threshold) {
    r.category = guess->category;
  } else if (m.fallback && !m.fallback_keeps && guess && guess->category != destination_[matched] &&
             (m.id.empty() || s_.categories[guess->category].id != m.id)) {
    r.category = catch_all(state, that, topic);
  }
  return r;
}

std::string Retriever::answer_of(std::size_t d) const {
  return s_.categories[d].id.empty() ? "#" + std::to_string(d) : s_.categories[d].id;
}

bool Retriever::is_broad(const Category& c) const {
  if (c.trigger != EventKind::Speech) return false;
  return c.fallback || std::all_of(c.pattern.begin(), c.pattern.end(), [](const std::string& w) { return is_wildcard(w); });
}

std::size_t Retriever::destination(std::size_t category) const { return destination_.at(category); }

std::vector<std::string> Retriever::terms(const std::vector<std::string>& words) const {
  auto in = stem_all(words);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < in.size();) {
    // The longest phrase of any set that starts here: "opening hours" before "open", so that no
    // word of a phrase is left over as a term of its own.
    const std::vector<std::string>* canonical = nullptr;
    std::size_t longest = 0;
    for (auto& set : synonyms_) {
      for (auto& phrase : set) {
        if (phrase.size() <= longest || i + phrase.size() > in.size() ||
            !std::equal(phrase.begin(), phrase.end(), in.begin() + static_cast<long>(i)))
          continue;
        canonical = &set.front();
        longest = phrase.size();
      }
    }
    if (!canonical) {
      if (!is_stop(in[i])) out.push_back(in[i]);
      ++i;
      continue;
    }
    for (auto& w : *canonical)
      if (!is_stop(w)) out.push_back(w);
    i += longest;
  }
  return out;
}

const Retriever::Index& Retriever::index_for(const std::string& state, const std::vector<std::string>& that,
                                             const std::vector<std::string>& topic) const {
  auto key = state + "|" + join_words(that) + "|" + join_words(topic);
  std::lock_guard lock(mutex_);
  if (indexes_.size() >= 64 && !indexes_.count(key)) indexes_.clear();  // <that> changes with every utterance
  auto [it, fresh] = indexes_.try_emplace(key);
  if (!fresh) return it->second;
  // One document per reachable answer category: its own words and those of the reachable
  // categories that lead to it.
  std::map<std::size_t, std::vector<std::string>> docs;
  std::map<std::size_t, std::vector<std::set<std::string>>> texts;
  for (std::size_t i = 0; i < s_.categories.size(); ++i) {
    auto& c = s_.categories[i];
    if (!reachable(c, state, that, topic)) continue;
    auto d = destination_[i];  // a broad pattern's fixed words still say what it is about
    if (!candidate_[d] || !reachable(s_.categories[d], state, that, topic)) continue;
    auto& doc = docs[d];
    doc.insert(doc.end(), terms_[i].begin(), terms_[i].end());
    auto& t = texts[d];
    for (auto& one : texts_[i]) t.emplace_back(one.begin(), one.end());
  }
  Index& x = it->second;
  double total = 0;
  for (auto& [d, words] : docs) {
    x.category.push_back(d);
    auto& tf = x.tf.emplace_back();
    for (auto& w : words) ++tf[w];
    for (auto& [w, n] : tf) ++x.df[w];
    x.length.push_back(static_cast<double>(words.size()));
    x.texts.push_back(std::move(texts[d]));
    total += static_cast<double>(words.size());
  }
  x.average = docs.empty() ? 1 : std::max(1.0, total / static_cast<double>(docs.size()));
  return x;
}

std::optional<Guess> Retriever::best(const std::vector<std::string>& input, const std::string& state,
                                     const std::vector<std::string>& that, const std::vector<std::string>& topic) const {
  auto r = rank(input, state, that, topic);
  if (r.empty()) return std::nullopt;
  return r.front();
}

std::vector<Guess> Retriever::rank(const std::vector<std::string>& input, const std::string& state,
                                   const std::vector<std::string>& that, const std::vector<std::string>& topic) const {
  const Index& x = index_for(state, that, topic);
  auto query = terms(input);
  if (x.category.empty() || std::all_of(query.begin(), query.end(), [](const std::string& q) { return kAskingWords.count(q) > 0; }))
    return {};
  const double n = static_cast<double>(x.category.size()), avg = x.average;
  auto idf = [&](const std::string& w) {
    auto it = x.df.find(w);
    double k = it == x.df.end() ? 0 : it->second;
    return std::log(1 + (n - k + 0.5) / (k + 0.5));
  };
  constexpr double k1 = 1.2, b = 0.3;
  struct Scored {
    std::size_t d;
    double score, covered;
  };
  std::vector<Scored> scored;
  // With known-share="long-words" a short word that no category knows is left out of the question's
  // weight: on speech it is mostly a filler heard as a word ("um" as "home", "hmm" as "them").
  auto ignored = [&](const std::string& q) {
    return s_.known_share == Script::KnownShare::LongWords && !x.df.count(q) && q.size() < 5;
  };
  double weight = 0;
  // A word no category knows counts half: visitors add words of their own ("great", "everything"),
  // but a question made mostly of unknown words is still not understood.
  for (auto& q : query)
    if (!ignored(q)) weight += x.df.count(q) ? idf(q) : 0.5 * idf(q);
  std::map<std::string, int> qf;
  for (auto& q : query) ++qf[q];
  for (std::size_t k = 0; k < x.category.size(); ++k) {
    double score = 0, covered = 0;
    for (auto& [q, count] : qf) {
      auto f = x.tf[k].find(q);
      if (f == x.tf[k].end()) continue;
      double tf = f->second;
      score += count * idf(q) * tf * (k1 + 1) / (tf + k1 * (1 - b + b * x.length[k] / avg));
      covered += count * idf(q);
    }
    // The words of one question go together: the share of the input that the category's closest
    // single text (pattern or example) holds, so "where" from one example and "walls" from another
    // do not add up to "where are the walls" as much as one example that says both.
    double closest = 0;
    for (auto& text : x.texts[k]) {
      double held = 0;
      for (auto& [q, count] : qf)
        if (text.count(q)) held += count * idf(q);
      closest = std::max(closest, held);
    }
    if (weight > 0) score *= kTogether + (1 - kTogether) * closest / weight;
    if (score > 0) scored.push_back({x.category[k], score, covered});
  }
  // The classifier's probability of each answer (summed over the categories that give it).
  const double mix = s_.classifier_weight;
  std::map<std::string, double> p_answer;
  auto answer = [&](std::size_t d) { return answer_of(d); };
  if (mix > 0) {
    std::vector<std::size_t> among;
    for (auto d : x.category) among.push_back(class_of_[d]);
    auto p = classifier().probabilities(classifier_features(query), among);
    for (std::size_t k = 0; k < x.category.size(); ++k) {
      p_answer[answer(x.category[k])] += p[k];
      bool listed = std::any_of(scored.begin(), scored.end(), [&](const Scored& y) { return y.d == x.category[k]; });
      if (!listed && p[k] > 0.1) scored.push_back({x.category[k], 0.0, 0.0});
    }
  }
  if (scored.empty()) return {};
  // Highest score first; ties go to the earlier category in the file, so the result never varies.
  std::sort(scored.begin(), scored.end(), [](const Scored& x, const Scored& y) {
    return x.score != y.score ? x.score > y.score : x.d < y.d;
  });
  // Each category's lead over the best category with another answer (several may share a d:id).
  std::vector<Guess> out;
  // The classifier ignores words it never saw, so "is the opera house open late" is as sure of
  // the opening hours as "open late": its probability counts only the share of the question's
  // weight that some category knows (issue 18: out-of-scope questions share a tour word or two).
  double full = 0, known = 0;
  for (auto& q : query) {
    if (ignored(q)) continue;
    full += idf(q);
    if (x.df.count(q)) known += idf(q);
  }
  const double known_share = full > 0 && s_.known_share != Script::KnownShare::Off ? known / full : 1.0;
  for (auto& c : scored) {
    double other = 0;
    for (auto& y : scored) {
      if (answer(y.d) != answer(c.d)) {
        other = y.score;
        break;
      }
    }
    double coverage = weight > 0 ? c.covered / weight : 0;
    double lead = c.score > 0 ? std::max(0.0, (c.score - other) / c.score) : 0.0;
    double bm25 = coverage * (0.5 + 0.5 * lead);
    double conf = mix > 0 ? (1 - mix) * bm25 + mix * p_answer[answer(c.d)] * known_share : bm25;
    // Mostly words that no answer knows, and one or two tour words: a question about something else
    // (out of scope is never answered as a topic); a decline keeps its confidence.
    if (known_share < s_.known_floor && s_.categories[c.d].id != kDeclineId) conf *= known_share / s_.known_floor;
    out.push_back(Guess{c.d, conf, c.score});
  }
  // With the classifier, the most confident first (ties: the higher BM25 score, then file order).
  if (mix > 0)
    std::stable_sort(out.begin(), out.end(), [](const Guess& x, const Guess& y) { return x.confidence > y.confidence; });
  return out;
}

}  // namespace dubravka::dialogue
