#include "dubravka/asr/endpointer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dubravka/asr/audio.hpp"

namespace dubravka::asr {
namespace {
constexpr std::int64_t kFrameNs = 10'000'000;  // 10 ms
constexpr double kEchoStepDb = 3.0;            // the most one frame may raise the echo estimate by
int frames_of(double seconds) { return std::max(1, static_cast<int>(std::lround(seconds * 100.0))); }
}  // namespace

Endpointer::Endpointer(EndpointerOptions options) : options_(options) {
  if (options_.end_silence <= 0 || options_.end_silence > 10) throw std::invalid_argument("end_silence must be in (0, 10] s");
}

int Endpointer::add_channel(const std::string& microphone, const std::string& area) {
  if (int c = channel_of(microphone); c >= 0) return c;
  Channel ch;
  ch.microphone = microphone;
  ch.area = area;
  channels_.push_back(std::move(ch));
  return static_cast<int>(channels_.size()) - 1;
}

int Endpointer::channel_of(const std::string& microphone) const {
  for (std::size_t i = 0; i < channels_.size(); ++i)
    if (channels_[i].microphone == microphone) return static_cast<int>(i);
  return -1;
}

double Endpointer::noise_floor_db(int channel) const { return channels_.at(static_cast<std::size_t>(channel)).noise; }
double Endpointer::echo_coupling_db(int channel) const { return channels_.at(static_cast<std::size_t>(channel)).coupling; }

TimePoint Endpointer::frame_time(std::int64_t g) const { return origin_ + Duration(g * kFrameNs); }

std::int64_t Endpointer::frame_at(TimePoint t) const {
  const std::int64_t d = (t - origin_).count();
  return d >= 0 ? (d + kFrameNs / 2) / kFrameNs : -((-d + kFrameNs / 2) / kFrameNs);
}

std::vector<EndpointEvent> Endpointer::push(int channel, TimePoint time, std::span<const std::int16_t> samples) {
  if (channel < 0 || channel >= channels()) throw std::out_of_range("Endpointer::push: no such channel");
  auto& ch = channels_[static_cast<std::size_t>(channel)];
  std::vector<EndpointEvent> early;
  if (ch.closed || ch.closing) {
    if (ch.closing) {  // back before its last audio was analysed: that utterance ends here
      ch.closing = false;
      if (ch.speaking) end_utterance(channel, ch.last_speech, early);
    }
    ch.closed = false;  // the source came back
    ch.started = false;
  }
  if (!have_origin_) {
    origin_ = time;
    have_origin_ = true;
  }
  // A new run when this is the first audio or it does not follow on from the last block.
  const TimePoint expected = ch.base + Duration(ch.run_samples * 62'500);  // 1/16000 s = 62500 ns
  if (!ch.started || std::llabs((time - expected).count()) > 20'000'000) {
    ch.started = true;
    ch.partial.clear();
    ch.base = time;
    ch.base_frame = frame_at(time);
    ch.run_samples = 0;
  }
  std::size_t i = 0;
  while (i < samples.size()) {
    const std::size_t want = kFrameSamples - ch.partial.size();
    const std::size_t take = std::min(want, samples.size() - i);
    ch.partial.insert(ch.partial.end(), samples.begin() + static_cast<std::ptrdiff_t>(i), samples.begin() + static_cast<std::ptrdiff_t>(i + take));
    i += take;
    ch.run_samples += static_cast<std::int64_t>(take);
    if (ch.partial.size() == kFrameSamples) {
      const std::int64_t g = ch.base_frame + (ch.run_samples - 1) / kFrameSamples;
      if (g >= next_frame_) {
        Frame f;
        f.level = level_db(ch.partial);
        f.samples = ch.partial;
        ch.frames[g] = std::move(f);
        ch.latest = std::max(ch.latest, g);
      }
      ch.partial.clear();
    }
  }
  auto out = process();
  if (early.empty()) return out;
  early.insert(early.end(), std::make_move_iterator(out.begin()), std::make_move_iterator(out.end()));
  return early;
}

void Endpointer::push_reference(TimePoint time, int sample_rate, std::span<const std::int16_t> samples) {
  if (sample_rate <= 0 || samples.empty()) return;
  if (!have_origin_) {
    origin_ = time;
    have_origin_ = true;
  }
  const std::size_t window = static_cast<std::size_t>(std::max(1, sample_rate / 100));
  for (std::size_t i = 0; i + 1 <= samples.size(); i += window) {
    const std::size_t n = std::min(window, samples.size() - i);
    const double level = level_db(samples.subspan(i, n));
    const TimePoint t = time + Duration(static_cast<std::int64_t>(static_cast<double>(i) * 1e9 / sample_rate));
    const std::int64_t g = frame_at(t);
    auto [it, fresh] = reference_.emplace(g, level);
    if (!fresh) it->second = std::max(it->second, level);
  }
  // Keep a bounded history.
  while (reference_.size() > 100000) reference_.erase(reference_.begin());
}

double Endpointer::reference_level(std::int64_t g, double window) const {
  const std::int64_t from = g - frames_of(window);
  double best = -120;
  for (auto it = reference_.lower_bound(from); it != reference_.end() && it->first <= g; ++it) best = std::max(best, it->second);
  return best;
}

std::vector<EndpointEvent> Endpointer::process() {
  std::vector<EndpointEvent> out;
  const int skew = frames_of(options_.max_skew);
  while (true) {
    std::int64_t newest = -1;
    bool any = false;
    for (auto& ch : channels_)
      if (!ch.closed && ch.started) {
        newest = std::max(newest, ch.latest);
        any = true;
      }
    if (!any || newest < next_frame_) break;
    bool ready = true;
    for (auto& ch : channels_) {
      if (ch.closed || ch.closing || !ch.started) continue;
      if (ch.latest < next_frame_ && ch.latest >= newest - skew) {
        ready = false;  // wait for it
        break;
      }
    }
    if (!ready) break;
    analyse(next_frame_, out);
    finish_closing(next_frame_, out);
    ++next_frame_;
    // Drop what falls before the analysis point.
    for (auto& ch : channels_)
      while (!ch.frames.empty() && ch.frames.begin()->first < next_frame_) ch.frames.erase(ch.frames.begin());
    while (!reference_.empty() && reference_.begin()->first < next_frame_ - 1000) reference_.erase(reference_.begin());
  }
  return out;
}

void Endpointer::analyse(std::int64_t g, std::vector<EndpointEvent>& out) {
  const std::size_t n = channels_.size();
  std::vector<const Frame*> frame(n, nullptr);
  for (std::size_t c = 0; c < n; ++c) {
    auto it = channels_[c].frames.find(g);
    if (it != channels_[c].frames.end()) frame[c] = &it->second;
  }
  const double ref = reference_level(g, options_.echo_window);
  const bool ref_active = ref > -55.0;
  // The coupling is learned against what she says now (the acoustic delay, not the reverberation):
  // right after she stops, the window's loud past would make the quiet microphone look like a weak echo.
  const double ref_now = reference_level(g, options_.echo_delay);
  const bool ref_now_active = ref_now > -55.0;
  std::vector<bool> cand(n, false), own(n, false);
  for (std::size_t c = 0; c < n; ++c) {
    auto& ch = channels_[c];
    if (!frame[c]) continue;
    const double e = frame[c]->level;
    const double threshold = ch.noise + (ch.speaking ? options_.hold_db : options_.start_db);
    const double echo = ref_active ? ref + ch.coupling + options_.echo_margin_db : -120.0;
    // Once speaking, far below the utterance's loudest frame is not the words any more: a recording's
    // room tone after them, or a noise frame that only just reaches the floor's hold threshold (one
    // such frame in each end silence kept a voice "on" for hundreds of ms after its last word).
    const double below_words = ch.speaking && options_.end_drop_db > 0 ? ch.peak - options_.end_drop_db : -120.0;
    cand[c] = ch.noise_frames > 0 && e > threshold && e > options_.min_level_db && e > echo && e > below_words;
    // Noise floor: follows quickly down, slowly up; not while the agent speaks or a user does.
    if (ch.noise_frames == 0) {
      ch.noise = e;
    } else if (!cand[c] && !ref_active) {
      const double rate = e < ch.noise ? 0.25 : (ch.noise_frames < 50 ? 0.1 : 0.01);
      ch.noise += rate * (e - ch.noise);
    }
    ch.noise = std::max(ch.noise, -100.0);
    ++ch.noise_frames;
    // Echo coupling: learned from frames the loudspeaker explains, as an upper envelope. It starts high
    // (the gate closed to her voice) and falls to what the microphone shows. A visitor speaking over her
    // must not raise it, or the gate learns him as her echo and closes on him: frames at the noise floor
    // (an echo under the noise is not heard: they only bound it from above), frames far above the
    // estimate and frames soon after one that stood out of the echo (double talk) do not raise it.
    if (cand[c]) ch.double_talk = frames_of(options_.double_talk_hold);
    else if (ch.double_talk > 0) --ch.double_talk;
    if (ref_now_active && !cand[c] && !ch.speaking && ch.double_talk == 0) {
      const double d = std::clamp(e - ref_now, -60.0, 20.0);
      const bool heard = e >= ch.noise + options_.hold_db;
      if (d < ch.coupling) ch.coupling += 0.03 * (d - ch.coupling);
      else if (heard && d <= ch.coupling + kEchoStepDb) ch.coupling += 0.3 * (d - ch.coupling);
    }
  }
  for (std::size_t c = 0; c < n; ++c) {
    if (!cand[c]) continue;
    own[c] = true;
    for (std::size_t o = 0; o < n; ++o)
      if (o != c && frame[o] && frame[c]->level < frame[o]->level - options_.crosstalk_db) own[c] = false;
  }
  const int start_frames = frames_of(options_.start_speech);
  const int end_frames = frames_of(options_.end_silence);
  const int lead_frames = frames_of(options_.pre_roll);
  const int max_frames = frames_of(options_.max_utterance);
  const std::size_t own_keep = static_cast<std::size_t>(max_frames + end_frames + 100);
  for (std::size_t c = 0; c < n; ++c) {
    auto& ch = channels_[c];
    if (!ch.started || ch.closed) continue;
    static const std::vector<std::int16_t> silence(kFrameSamples, 0);
    const std::vector<std::int16_t>& samples = frame[c] ? frame[c]->samples : silence;
    ch.own.emplace_back(g, own[c]);
    while (ch.own.size() > own_keep) ch.own.pop_front();
    double margin = 0;
    for (std::size_t o = 0; o < n; ++o)
      if (o != c && frame[o] && frame[c]) margin = frame[c]->level - frame[o]->level;
    if (!ch.speaking) {
      ch.history.push_back(samples);
      while (ch.history.size() > static_cast<std::size_t>(lead_frames + start_frames)) ch.history.pop_front();
      ch.run = own[c] ? ch.run + 1 : 0;
      if (ch.run >= start_frames) {
        ch.speaking = true;
        ch.start_frame = g - ch.run + 1;
        ch.last_speech = g;
        ch.speech_frames = ch.run;
        ch.level_sum = 0;
        ch.margin_sum = 0;
        ch.peak = frame[c] ? frame[c]->level : -120.0;
        ch.collided = false;
        ch.audio.clear();
        for (auto& h : ch.history) ch.audio.insert(ch.audio.end(), h.begin(), h.end());
        const std::int64_t first_kept = g - static_cast<std::int64_t>(ch.history.size()) + 1;
        ch.lead_in = static_cast<double>(ch.start_frame - first_kept) * 0.01;
        ch.history.clear();
        ch.run = 0;
        EndpointEvent e;
        e.kind = EndpointEvent::Kind::SpeechStart;
        e.channel = static_cast<int>(c);
        e.time = frame_time(ch.start_frame);
        out.push_back(std::move(e));
      }
    } else {
      ch.audio.insert(ch.audio.end(), samples.begin(), samples.end());
      if (own[c]) {
        ch.last_speech = g;
        ++ch.speech_frames;
        if (frame[c]) {
          ch.level_sum += frame[c]->level;
          ch.peak = std::max(ch.peak, frame[c]->level);
        }
        ch.margin_sum += margin;
      }
      if (g - ch.last_speech >= end_frames || g - ch.start_frame + 1 >= max_frames) {
        end_utterance(static_cast<int>(c), ch.last_speech, out);
      } else if (options_.speculate_after > 0 && g - ch.last_speech == frames_of(options_.speculate_after) &&
                 ch.speech_frames * 0.01 >= options_.min_speech) {
        EndpointEvent e;
        e.kind = EndpointEvent::Kind::Tentative;
        e.channel = static_cast<int>(c);
        e.time = frame_time(g + 1);
        e.utterance = utterance_of(ch, static_cast<int>(c), ch.last_speech, ch.audio);
        e.utterance->collided = ch.collided || overlap_with_others(static_cast<int>(c), ch.last_speech, nullptr) >= options_.collision_overlap;
        out.push_back(std::move(e));
      }
    }
  }
}

// Simultaneous own speech on the other channels during channel c's utterance (up to end_frame): the
// largest overlap among those that reach collision_overlap, who they are added to *who.
double Endpointer::overlap_with_others(int c, std::int64_t end_frame, std::vector<int>* who) const {
  const auto& ch = channels_[static_cast<std::size_t>(c)];
  double overlap = 0;
  for (std::size_t o = 0; o < channels_.size(); ++o) {
    if (static_cast<int>(o) == c) continue;
    int both = 0;
    for (auto& [g, is_own] : channels_[o].own)
      if (is_own && g >= ch.start_frame && g <= end_frame) ++both;
    if (both * 0.01 >= options_.collision_overlap) {
      overlap = std::max(overlap, both * 0.01);
      if (who) who->push_back(static_cast<int>(o));
    }
  }
  return overlap;
}

// The utterance of channel c ending with frame end_frame: the lead-in, the speech and a short tail.
Utterance Endpointer::utterance_of(const Channel& ch, int c, std::int64_t end_frame, std::vector<std::int16_t> audio) const {
  Utterance u;
  u.channel = c;
  u.microphone = ch.microphone;
  u.area = ch.area;
  u.start = frame_time(ch.start_frame);
  u.end = frame_time(end_frame + 1);
  u.lead_in = ch.lead_in;
  const std::int64_t first_frame = ch.start_frame - static_cast<std::int64_t>(std::lround(ch.lead_in * 100));
  const std::int64_t keep_until = std::min<std::int64_t>(end_frame + frames_of(options_.tail), first_frame + static_cast<std::int64_t>(audio.size() / kFrameSamples) - 1);
  const std::size_t keep = static_cast<std::size_t>(std::max<std::int64_t>(0, keep_until - first_frame + 1)) * kFrameSamples;
  audio.resize(std::min(keep, audio.size()));
  u.samples = std::move(audio);
  u.speech_seconds = ch.speech_frames * 0.01;
  u.mean_level_db = ch.speech_frames > 0 ? ch.level_sum / ch.speech_frames : -120;
  u.level_margin_db = ch.speech_frames > 0 ? ch.margin_sum / ch.speech_frames : 0;
  return u;
}

void Endpointer::end_utterance(int c, std::int64_t end_frame, std::vector<EndpointEvent>& out) {
  auto& ch = channels_[static_cast<std::size_t>(c)];
  if (!ch.speaking) return;
  ch.speaking = false;
  EndpointEvent end;
  end.kind = EndpointEvent::Kind::SpeechEnd;
  end.channel = c;
  end.time = frame_time(end_frame + 1);
  out.push_back(end);
  const double speech = ch.speech_frames * 0.01;
  std::vector<int> who{c};
  const double overlap = overlap_with_others(c, end_frame, &who);
  if (who.size() > 1 && speech >= options_.min_speech) {
    ch.collided = true;
    const bool already = last_collision_end_ >= ch.start_frame;
    for (std::size_t k = 1; k < who.size(); ++k) {
      auto& other = channels_[static_cast<std::size_t>(who[k])];
      if (other.speaking) other.collided = true;
    }
    if (!already) {
      EndpointEvent e;
      e.kind = EndpointEvent::Kind::Collision;
      e.channel = c;
      e.time = frame_time(end_frame + 1);
      e.overlap = overlap;
      e.channels = who;
      out.push_back(std::move(e));
    }
    last_collision_end_ = std::max(last_collision_end_, end_frame);
  }
  if (speech >= options_.min_speech) {
    Utterance u = utterance_of(ch, c, end_frame, std::move(ch.audio));
    u.collided = ch.collided;
    EndpointEvent e;
    e.kind = EndpointEvent::Kind::Utterance;
    e.channel = c;
    e.time = u.end;
    e.utterance = std::move(u);
    out.push_back(std::move(e));
  }
  ch.audio.clear();
  ch.collided = false;
}

void Endpointer::finish_closing(std::int64_t g, std::vector<EndpointEvent>& out) {
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    auto& ch = channels_[c];
    if (!ch.closing || ch.latest > g) continue;
    if (ch.speaking) end_utterance(static_cast<int>(c), ch.last_speech, out);
    ch.closing = false;
    ch.closed = true;
    ch.frames.clear();
    ch.partial.clear();
    ch.run = 0;
    ch.history.clear();
  }
}

std::vector<EndpointEvent> Endpointer::close_channel(int channel) {
  if (channel < 0 || channel >= channels()) return {};
  auto& ch = channels_[static_cast<std::size_t>(channel)];
  if (ch.closed) return {};
  // What it delivered is still analysed (the other channels may lag behind it); then it closes.
  ch.closing = true;
  std::vector<EndpointEvent> out;
  if (!ch.started || ch.latest < next_frame_) finish_closing(next_frame_, out);
  auto more = process();
  out.insert(out.end(), more.begin(), more.end());
  return out;
}

std::vector<EndpointEvent> Endpointer::flush() {
  std::vector<EndpointEvent> out;
  // Analyse whatever is buffered, then end what is still open.
  for (auto& ch : channels_) ch.latest = std::max(ch.latest, next_frame_ - 1);
  while (true) {
    std::int64_t newest = -1;
    for (auto& ch : channels_)
      if (!ch.frames.empty()) newest = std::max(newest, ch.frames.rbegin()->first);
    if (newest < next_frame_) break;
    analyse(next_frame_, out);
    finish_closing(next_frame_, out);
    ++next_frame_;
    for (auto& ch : channels_)
      while (!ch.frames.empty() && ch.frames.begin()->first < next_frame_) ch.frames.erase(ch.frames.begin());
  }
  finish_closing(next_frame_, out);
  for (std::size_t c = 0; c < channels_.size(); ++c)
    if (channels_[c].speaking) end_utterance(static_cast<int>(c), channels_[c].last_speech, out);
  return out;
}

}  // namespace dubravka::asr

