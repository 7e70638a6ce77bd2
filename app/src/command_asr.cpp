// `dubravka asr --wav LEFT.wav [--wav2 RIGHT.wav] --grammar FILE.jsgf`: runs the speech recognizer on
// two localized microphones (WAV files, a recorded session or PortAudio devices) and prints the bus
// messages it produces as JSON lines (the event-log line format) on standard output.
#include <csignal>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "asr_option.hpp"
#include "dubravka/app/commands.hpp"
#include "dubravka/asr/capture.hpp"
#include "dubravka/asr/jsgf.hpp"
#include "dubravka/asr/pipeline.hpp"
#include "dubravka/asr/portaudio_source.hpp"
#include "dubravka/asr/session_source.hpp"
#include "dubravka/core/event_log.hpp"
#include "dubravka/core/local_bus.hpp"
#include "dubravka/core/media.hpp"
#include "dubravka/core/session.hpp"
#include "dubravka/kiosk/state_recognition.hpp"

namespace dubravka::app {
namespace {

struct AsrArgs {
  std::string wav, wav2, session, grammar, keywords, device, device2;
  std::string name;
  std::string script, state;        // the kiosk's recognition in a dialogue state
  std::vector<std::string> after;   // chat lines run before (context)
  std::string left_area = "left", right_area = "right";
  int end_silence_ms = 500;
  double seconds = 0;
  bool realtime = false;
  bool open_decode = false;
  bool decode_collisions = false;
  bool stats = false;
  bool list_devices = false;
  std::vector<std::string> asr_options;  // NAME=VALUE thresholds (asr::set_recognizer_option)
};

volatile std::sig_atomic_t interrupted = 0;

void print_diagnostics(const InputError& e) {
  for (const auto& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
}

bool read_file(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

// "NAME" or "NAME:CHANNEL"
asr::PortAudioOptions device_options(const std::string& spec) {
  asr::PortAudioOptions o;
  o.device = spec;
  if (auto colon = spec.rfind(':'); colon != std::string::npos && colon + 1 < spec.size() &&
                                    spec.find_first_not_of("0123456789", colon + 1) == std::string::npos) {
    o.device = spec.substr(0, colon);
    o.channel = std::stoi(spec.substr(colon + 1));
  }
  return o;
}

int run_asr(const AsrArgs& args) {
  if (args.list_devices) {
    std::string error;
    auto devices = asr::list_input_devices(&error);
    if (!error.empty()) std::cerr << error << "\n";
    if (devices.empty()) std::cerr << "no audio input devices\n";
    for (auto& d : devices)
      std::cout << d.index << ": " << d.name << " (" << d.channels << " channel(s), " << d.default_rate << " Hz)" << (d.is_default ? " [default]" : "") << "\n";
    return devices.empty() ? 1 : 0;
  }
  const int inputs = (!args.wav.empty() ? 1 : 0) + (!args.session.empty() ? 1 : 0) + (!args.device.empty() ? 1 : 0);
  if (inputs != 1) {
    std::cerr << "dubravka asr: give exactly one of --wav, --session or --device\n";
    return 2;
  }
  if (!args.wav2.empty() && args.wav.empty()) {
    std::cerr << "dubravka asr: --wav2 needs --wav\n";
    return 2;
  }
  if (!args.script.empty() && (args.state.empty() || !args.grammar.empty() || !args.keywords.empty())) {
    std::cerr << "dubravka asr: --script needs --state NAME, and takes neither --grammar nor --keywords\n";
    return 2;
  }
  if ((!args.state.empty() || !args.after.empty()) && args.script.empty()) {
    std::cerr << "dubravka asr: --state and --after need --script FILE\n";
    return 2;
  }
  if (args.grammar.empty() && args.keywords.empty() && args.script.empty()) {
    std::cerr << "dubravka asr: give --grammar FILE.jsgf and/or --keywords FILE, or --script FILE --state NAME\n";
    return 2;
  }
  RecognitionGrammar grammar;
  if (!args.script.empty()) {
    try {
      grammar = kiosk::state_recognition(args.script, args.state, args.after);
    } catch (const InputError& e) {
      std::cerr << "dubravka asr: no recognition for that state:\n";
      print_diagnostics(e);
      return 2;
    }
  }
  if (!args.name.empty()) grammar.name = args.name;
  if (!args.grammar.empty()) {
    if (!read_file(args.grammar, grammar.jsgf)) {
      std::cerr << args.grammar << ": cannot read the grammar\n";
      return 2;
    }
    if (grammar.name.empty()) grammar.name = std::filesystem::path(args.grammar).stem().string();
    try {
      asr::parse_jsgf(grammar.jsgf, args.grammar);
    } catch (const InputError& e) {
      std::cerr << "dubravka asr: the grammar cannot be used:\n";
      print_diagnostics(e);
      return 2;
    }
  }
  if (!args.keywords.empty()) {
    std::string text;
    if (!read_file(args.keywords, text)) {
      std::cerr << args.keywords << ": cannot read the keyword list\n";
      return 2;
    }
    try {
      for (auto& k : asr::parse_keywords(text, args.keywords)) {
        std::string line = k.phrase;
        if (k.threshold > 0) {
          std::ostringstream t;
          t << " /" << k.threshold << "/";
          line += t.str();
        }
        grammar.keywords.push_back(line);
      }
    } catch (const InputError& e) {
      std::cerr << "dubravka asr: the keyword list cannot be used:\n";
      print_diagnostics(e);
      return 2;
    }
    if (grammar.name.empty()) grammar.name = std::filesystem::path(args.keywords).stem().string();
  }
  // Check the files before starting anything, so that a bad one is named clearly.
  for (const auto* f : {&args.wav, &args.wav2}) {
    if (f->empty()) continue;
    try {
      asr::load_wav(*f);
    } catch (const InputError& e) {
      std::cerr << "dubravka asr: the audio cannot be used:\n";
      print_diagnostics(e);
      return 2;
    }
  }
  Session session;
  if (!args.session.empty()) {
    try {
      SessionLoadOptions lo;
      lo.decode_all_frames = false;
      session = load_session(args.session, lo);
    } catch (const InputError& e) {
      std::cerr << "dubravka asr: cannot use the session:\n";
      print_diagnostics(e);
      return 2;
    }
    if (session.microphones.empty()) {
      std::cerr << "dubravka asr: session " << session.name << " has no microphone\n";
      return 2;
    }
  }

  SystemClock clock;
  LocalBus bus;
  std::mutex out_mutex;
  SubscribeOptions so;
  so.delivery = Delivery::Inline;
  so.name = "asr printer";
  auto printer = [&](const Message& m) {
    std::lock_guard lock(out_mutex);
    std::cout << encode_event_line(m) << "\n" << std::flush;
  };
  auto sub1 = bus.subscribe("input.speech.*", printer, so);
  auto sub2 = bus.subscribe(std::string(SourceStatus::kType), printer, so);

  asr::AsrOptions options;
  options.endpoint.end_silence = args.end_silence_ms / 1000.0;
  options.recognizer.open_decode = args.open_decode;
  if (!apply_asr_options(options.recognizer, args.asr_options, "dubravka asr")) return 2;
  options.decode_collisions = args.decode_collisions;
  std::unique_ptr<asr::AsrPipeline> pipeline;
  try {
    pipeline = std::make_unique<asr::AsrPipeline>(bus, clock, options);
    pipeline->set_grammar(grammar);
  } catch (const InputError& e) {
    print_diagnostics(e);
    return 2;
  }
  asr::CaptureOptions co;
  co.realtime = args.realtime;
  asr::Capture capture(bus, clock, co);
  bool live = false;
  if (!args.wav.empty()) {
    pipeline->add_microphone("left", args.left_area);
    capture.add(std::make_unique<asr::WavSource>(args.wav, asr::SourceSpec{"left", args.left_area}));
    if (!args.wav2.empty()) {
      pipeline->add_microphone("right", args.right_area);
      capture.add(std::make_unique<asr::WavSource>(args.wav2, asr::SourceSpec{"right", args.right_area}));
    }
  } else if (!args.session.empty()) {
    for (auto& m : session.microphones) {
      pipeline->add_microphone(m.id, m.area);
      capture.add(std::make_unique<asr::SessionMicSource>(session, m.id));
    }
  } else {
    live = true;
    pipeline->add_microphone("left", args.left_area);
    capture.add(std::make_unique<asr::PortAudioSource>(asr::SourceSpec{"left", args.left_area}, device_options(args.device), clock));
    if (!args.device2.empty()) {
      pipeline->add_microphone("right", args.right_area);
      capture.add(std::make_unique<asr::PortAudioSource>(asr::SourceSpec{"right", args.right_area}, device_options(args.device2), clock));
    }
  }
  std::signal(SIGINT, [](int) { interrupted = 1; });
  capture.start();
  if (live) {
    const TimePoint until = clock.now() + from_seconds(args.seconds > 0 ? args.seconds : 1e9);
    while (!interrupted && clock.now() < until) clock.sleep_until(std::min(until, clock.now() + Duration(std::chrono::milliseconds(100))));
    capture.stop();
  } else {
    capture.wait_files();
  }
  pipeline->finish();
  const auto st = pipeline->stats();
  const auto cs = capture.stats();
  if (args.stats) {
    std::cerr << "asr: " << st.utterances << " utterance(s): " << st.recognized << " recognized, " << st.unrecognized << " unrecognized, "
              << st.collisions << " collision(s); decoded " << st.audio_seconds << " s of audio in " << st.cpu_seconds << " s CPU";
    if (st.audio_seconds > 0) std::cerr << " (real-time factor " << st.cpu_seconds / st.audio_seconds << ")";
    std::cerr << "\n";
  }
  sub1.unsubscribe();
  sub2.unsubscribe();
  bus.shutdown();
  if (st.grammar_errors > 0) return 2;
  return cs.failures > 0 ? 1 : 0;
}

}  // namespace

void add_asr_command(CLI::App& root, int& exit_code) {
  auto args = std::make_shared<AsrArgs>();
  CLI::App* cmd = root.add_subcommand("asr", "Recognize speech in WAV files (two localized microphones) and print bus messages as JSON lines");
  cmd->add_option("--wav", args->wav, "The left user's microphone (WAV, any rate: resampled to 16 kHz)");
  cmd->add_option("--wav2", args->wav2, "The right user's microphone");
  cmd->add_option("--session", args->session, "A recorded session folder: its microphones instead of --wav");
  cmd->add_option("--device", args->device, "Live capture: PortAudio input device NAME[:CHANNEL] for the left user ('default')");
  cmd->add_option("--device2", args->device2, "Live capture: device NAME[:CHANNEL] for the right user");
  cmd->add_flag("--list-devices", args->list_devices, "List the audio input devices and exit");
  cmd->add_option("--grammar", args->grammar, "JSGF grammar: what can be said (e.g. from `dubravka chat` :grammar)");
  cmd->add_option("--keywords", args->keywords, "Keyword list, one phrase per line, optional /threshold/");
  cmd->add_option("--script", args->script, "A dialogue script: listen as the kiosk does in --state (instead of --grammar)");
  cmd->add_option("--state", args->state, "The dialogue state whose recognition is used (with --script)");
  cmd->add_option("--after", args->after, "A chat line run from the script's start first (\"left: yes\"); repeatable; the dialogue must then be in --state");
  cmd->add_option("--name", args->name, "Grammar name echoed in the messages (default: the file's stem)");
  cmd->add_option("--end-silence", args->end_silence_ms, "Silence that ends an utterance, in ms")
      ->check(CLI::Range(50, 5000))
      ->capture_default_str();
  cmd->add_option("--left-area", args->left_area, "User area of the first microphone")->capture_default_str();
  cmd->add_option("--right-area", args->right_area, "User area of the second microphone")->capture_default_str();
  cmd->add_option("--seconds", args->seconds, "Live capture: stop after this many seconds (default: Ctrl-C)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--realtime", args->realtime, "Read the files at the pace a microphone would deliver them");
  cmd->add_flag("--open-decode", args->open_decode, "Decode rejected speech with the general language model (the hypothesis field)");
  cmd->add_flag("--decode-collisions", args->decode_collisions, "Also decode utterances that collided");
  cmd->add_option("--asr-option", args->asr_options, "A recognizer threshold NAME=VALUE (asr/README.md lists them); repeatable");
  cmd->add_flag("--stats", args->stats, "Print counts and the real-time factor on standard error");
  cmd->callback([args, &exit_code] { exit_code = run_asr(*args); });
}

}  // namespace dubravka::app
