// The realizer's feedback on the lines the engine sent: how far each got (sentence starts, for resuming
// an interrupted line from the sentence that was cut off) and lines it dropped before they began.
#include <algorithm>

#include "engine_impl.hpp"

namespace dubravka::dialogue {

// A line the realizer dropped before its first word: said later as new (d:resume, InterruptedUnsaid),
// after what an older interruption keeps; its timers wait for the next line instead of running as if said.
void Engine::Impl::keep_unsaid(const Spoken& s) {
  orphaned.push_back(s.bml_id);
  if (!s.resumable) return;
  if (interrupted) {
    interrupted->text += " " + s.text;
    return;
  }
  interrupted = s;
  vars["Interrupted"] = vars["InterruptedUnsaid"] = "true";
  const auto kept = squeeze_spaces(s.text);
  vars["InterruptedQuestion"] = !kept.empty() && kept.back() == '?' ? "true" : "false";
}

void Engine::progress(const std::string& bml_id, std::size_t word_index) {
  for (Spoken& s : impl_->queue)
    if (s.bml_id == bml_id) s.reached = std::max(s.reached, word_index);
}

void Engine::progress(const std::string& bml_id, std::size_t word_index, TimePoint at) {
  impl_->progress_seen = true;
  for (Spoken& s : impl_->queue)
    if (s.bml_id == bml_id && (word_index > s.reached || !s.reached_at)) {
      s.reached = std::max(s.reached, word_index);
      // Only a sentence's start times it (a beat's mark inside a sentence is not where it began).
      const auto words = split_words(s.full_text);
      const bool starts = word_index == 0 || (word_index < words.size() && ends_sentence(words[word_index - 1]));
      if (starts) s.reached_at = at;
    }
}

void Engine::paused(const std::string& bml_id, bool paused, TimePoint at) {
  for (Spoken& s : impl_->queue) {
    if (s.bml_id != bml_id) continue;
    if (paused) {
      if (!s.paused_at) s.paused_at = at;
    } else if (s.paused_at) {
      const Duration held = at > *s.paused_at ? at - *s.paused_at : Duration{};
      if (s.reached_at) *s.reached_at += held;
      if (s.front_since) *s.front_since += held;
      s.paused_at.reset();
    }
  }
}

std::vector<Output> Engine::dropped(const std::string& bml_id) {
  auto outs = poll();
  auto& queue = impl_->queue;
  auto it = std::find_if(queue.begin(), queue.end(), [&](const Spoken& s) { return s.bml_id == bml_id; });
  if (it == queue.end()) return outs;  // not queued: the engine itself replaced it, or it was said
  it->dropped = true;
  InputEvent e;
  e.kind = EventKind::Finished;
  e.value = bml_id;
  e.time = impl_->clock.now();
  impl_->run(e, outs);  // when nothing else is queued she is silent now: the script hears `finished`
  return outs;
}

}  // namespace dubravka::dialogue
