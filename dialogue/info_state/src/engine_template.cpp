// Evaluating a template's body: AIML's elements and the extensions' effects (timers, state, resume).
#include "builtin_variables.hpp"
#include "engine_impl.hpp"

namespace dubravka::dialogue {

std::string Engine::Impl::eval(const std::vector<Node>& nodes, Frame& f) {
  std::string out;
  for (auto& n : nodes) out += eval(n, f);
  return out;
}

std::string Engine::Impl::capture(const std::vector<std::string>& caps, int index) {
  auto i = static_cast<std::size_t>(index - 1);
  return i < caps.size() ? to_lower(caps[i]) : "";
}

bool Engine::Impl::branch_holds(const Branch& b, const std::string& default_name) const {
  if (b.test && !evaluate(*b.test, [this](const std::string& n) { return lookup(n); })) return false;
  if (!b.value) return true;
  auto value = lookup(b.name ? *b.name : default_name).value_or("");
  auto words = normalise_input(value);
  if (*b.value == "*") return !words.empty();
  std::vector<std::string> caps;
  return match_words(split_words(*b.value), words, caps);
}

std::string Engine::Impl::srai(const std::string& text, Frame& f, Position where) {
  if (f.depth >= options.srai_depth_limit) {
    warn(where, "srai nested deeper than " + std::to_string(options.srai_depth_limit) + " levels; stopped");
    return "";
  }
  auto choice = understand(normalise_input(text));
  if (!choice) return "";
  if (!choice->category->id.empty()) answer_ids.push_back(choice->category->id);
  if (!choice->chosen->addressee.empty() && answering && !srai_addressee)
    srai_addressee = vars["Addressee"] = resolve_addressee(choice->chosen->addressee, *answering);
  if (choice->chosen->priority && priority_open && !srai_priority) srai_priority = choice->chosen->priority;
  if (!choice->chosen->author_bml.empty() && !srai_bml) srai_bml = choice->chosen->author_bml;
  Frame inner{choice->category, std::move(choice->captures), f.depth + 1};
  return eval(choice->chosen->body, inner);
}

std::string Engine::Impl::eval(const Node& n, Frame& f) {
  switch (n.kind) {
    case NodeKind::Text: return n.text;
    case NodeKind::Star: return capture(f.captures.stars, n.index);
    case NodeKind::ThatStar: return capture(f.captures.thatstars, n.index);
    case NodeKind::TopicStar: return capture(f.captures.topicstars, n.index);
    case NodeKind::Srai: return srai(eval(n.children, f), f, n.where);
    case NodeKind::Sr: return srai(capture(f.captures.stars, 1), f, n.where);
    case NodeKind::Set: {
      auto value = squeeze_spaces(eval(n.children, f));
      assign(n.text, value, n.where);
      return lookup(n.text).value_or("");
    }
    case NodeKind::Get: return lookup(n.text).value_or("");
    case NodeKind::Think: eval(n.children, f); return "";
    case NodeKind::Uppercase: return to_upper(eval(n.children, f));
    case NodeKind::Lowercase: return to_lower(eval(n.children, f));
    case NodeKind::Bot: {
      auto it = script->bot.find(n.text);
      return it == script->bot.end() ? "" : it->second;
    }
    case NodeKind::Condition:
      for (auto& b : n.branches) {
        if (branch_holds(b, n.condition_name)) return eval(b.body, f);
      }
      return "";
    case NodeKind::Random: {
      if (n.branches.empty()) return "";
      auto pick = static_cast<std::size_t>(rng() % n.branches.size());
      return eval(n.branches[pick].body, f);
    }
    case NodeKind::Effect: {
      if (n.has_add) {
        long sum = 0;
        if (__builtin_add_overflow(std::stol(vars[n.text]), n.add, &sum)) {
          warn(n.where, "'" + n.text + "' would overflow; it keeps " + vars[n.text]);
        } else {
          assign(n.text, std::to_string(sum), n.where);
        }
      } else {
        assign(n.text, n.children.empty() ? n.value : squeeze_spaces(eval(n.children, f)), n.where);
      }
      return "";
    }
    case NodeKind::Goto:
      // What was cut off belonged to the state left behind: it is not resumed in the new one.
      if (n.text != state) {
        interrupted.reset();
        vars["Interrupted"] = vars["InterruptedQuestion"] = vars["InterruptedUnsaid"] = "false";
      }
      set_state(n.text);
      return "";
    case NodeKind::StartTimer: {
      cancel_timer(n.text);
      PendingTimer timer{n.text, now + from_seconds(n.seconds), timer_order++, std::nullopt, from_seconds(n.seconds)};
      if (options.timers_after_speech && n.value != "now") timer.after_block = std::string();
      timers.push_back(std::move(timer));
      return "";
    }
    case NodeKind::CancelTimer: cancel_timer(n.text); return "";
    case NodeKind::Repeat: return " " + last_text + " ";
    case NodeKind::Resume: {
      if (!interrupted) return "";
      auto text = interrupted->text;
      resumed_text = text;  // so "As I was saying" does not pile up if this is interrupted too
      interrupted.reset();
      vars["Interrupted"] = vars["InterruptedQuestion"] = vars["InterruptedUnsaid"] = "false";
      return " " + text + " ";
    }
  }
  return "";
}

}  // namespace dubravka::dialogue
