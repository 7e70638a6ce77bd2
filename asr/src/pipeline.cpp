// The ASR pipeline: audio blocks from the bus into the endpointer, utterances to the microphones' workers
// (pipeline_worker.cpp), the grammar each state asks for, and the statistics.
#include "pipeline_impl.hpp"

namespace dubravka::asr {

AsrPipeline::AsrPipeline(Bus& bus, Clock& clock, AsrOptions options) : impl_(std::make_unique<Impl>(bus, clock, std::move(options))) {
  auto& d = *impl_;
  SubscribeOptions inline_options;
  inline_options.delivery = Delivery::Inline;
  inline_options.name = "asr audio";
  d.subscriptions.push_back(bus.subscribe(
      std::string(AudioBlock::kType),
      [&d](const Message& m) {
        const auto* b = m.get<AudioBlock>();
        if (!b || b->samples.empty()) return;
        std::lock_guard lock(d.ep_mutex);
        if (b->sample_rate != kSampleRate) {
          spdlog::warn("asr: mic.{} delivers {} Hz audio; 16000 expected, block ignored", b->microphone, b->sample_rate);
          return;
        }
        const int c = d.channel_for(b->microphone, b->area);
        d.handle(d.endpointer.push(c, m.origin, b->samples));
      },
      inline_options));
  inline_options.name = "asr agent audio";
  d.subscriptions.push_back(bus.subscribe(
      std::string(AgentAudio::kType),
      [&d](const Message& m) {
        const auto* a = m.get<AgentAudio>();
        if (!a) return;
        std::lock_guard lock(d.ep_mutex);
        d.endpointer.push_reference(m.origin, a->sample_rate, a->samples);
      },
      inline_options));
  inline_options.name = "asr grammar";
  d.subscriptions.push_back(bus.subscribe(
      std::string(RecognitionGrammar::kType),
      [this](const Message& m) {
        RecognitionGrammar g;
        if (const auto* typed = m.get<RecognitionGrammar>()) {
          g = *typed;
        } else {
          try {
            g = m.payload_json().get<RecognitionGrammar>();
          } catch (const std::exception& e) {
            spdlog::warn("asr: unreadable dialogue.grammar message: {}", e.what());
            return;
          }
        }
        try {
          set_grammar(g);
        } catch (const InputError& e) {
          std::string why;
          for (auto& diag : e.diagnostics()) why += (why.empty() ? "" : "; ") + diag.to_string();
          spdlog::warn("asr: grammar '{}' refused, keeping the previous one: {}", g.name, why);
          std::lock_guard lock(impl_->stats_mutex);
          ++impl_->stats.grammar_errors;
        }
      },
      inline_options));
  inline_options.name = "asr source status";
  d.subscriptions.push_back(bus.subscribe(
      std::string(SourceStatus::kType),
      [&d](const Message& m) {
        const auto* s = m.get<SourceStatus>();
        if (!s || s->device.rfind("mic.", 0) != 0) return;
        if (s->state != SourceStatus::State::Failed && s->state != SourceStatus::State::Ended) return;
        std::lock_guard lock(d.ep_mutex);
        const int c = d.endpointer.channel_of(s->device.substr(4));
        if (c >= 0) d.handle(d.endpointer.close_channel(c));
      },
      inline_options));
}

AsrPipeline::~AsrPipeline() = default;

void AsrPipeline::set_grammar(const RecognitionGrammar& grammar) {
  const std::filesystem::path source = grammar.name.empty() ? "grammar" : grammar.name;
  if (grammar.jsgf.empty() && grammar.keywords.empty()) throw InputError(Diagnostic{source, 0, 0, "neither a JSGF grammar nor keywords"});
  if (!grammar.jsgf.empty()) parse_jsgf(grammar.jsgf, source);  // throws with every problem
  for (auto& k : grammar.keywords) parse_keywords(k, source);
  {
    std::lock_guard lock(impl_->grammar_mutex);
    impl_->grammar = grammar;
    ++impl_->grammar_generation;
  }
  std::lock_guard lock(impl_->workers_mutex);
  for (auto& w : impl_->workers) {
    { std::lock_guard wl(w->mutex); }  // a worker between its check and its wait sees the new generation
    w->wake.notify_all();
  }
}

void AsrPipeline::add_microphone(const std::string& microphone, const std::string& area) {
  std::lock_guard lock(impl_->ep_mutex);
  impl_->channel_for(microphone, area);
}

void AsrPipeline::finish() {
  {
    std::lock_guard lock(impl_->ep_mutex);
    impl_->handle(impl_->endpointer.flush());
  }
  impl_->wait_idle();
}

AsrStats AsrPipeline::stats() const {
  std::lock_guard lock(impl_->stats_mutex);
  return impl_->stats;
}

}  // namespace dubravka::asr
