#include "behaviour_track.hpp"

#include <pugixml.hpp>

#include "dubravka/core/behaviour_messages.hpp"
#include "payload_as.hpp"

namespace dubravka::kiosk {
namespace {
std::string local_name(const char* name) {
  std::string n = name;
  const auto colon = n.find(':');
  return colon == std::string::npos ? n : n.substr(colon + 1);
}
}  // namespace

std::string locomotion_toward(const std::string& target) {
  if (target == "user.left") return "left";
  if (target == "user.right") return "right";
  if (target == "user" || target == "user.both") return "both";
  return "home";
}

BehaviourTrack::BlockTimes& BehaviourTrack::block(const std::string& id) {
  for (auto& b : blocks_)
    if (b.block == id) return b;
  blocks_.push_back({id, std::nullopt, std::nullopt});
  return blocks_.back();
}

void BehaviourTrack::add(const Message& m, double t) {
  if (auto request = payload_as<BmlRequest>(m)) {
    pugi::xml_document doc;
    if (!doc.load_string(request->xml.c_str())) return;  // the realizer reports bad BML itself
    for (pugi::xml_node root : doc.children()) {
      if (local_name(root.name()) != "bml") continue;
      const std::string block_id = root.attribute("id").value();
      // A block id can come again (a resumed block): its new behaviours replace nothing already seen.
      for (pugi::xml_node b : root.children()) {
        if (b.type() != pugi::node_element) continue;
        BehaviourEvent e;
        e.block = block_id;
        e.id = b.attribute("id").value();
        e.element = local_name(b.name());
        e.target = b.attribute("target").value();
        e.lexeme = b.attribute("lexeme").value();
        e.requested = t;
        events_.push_back(std::move(e));
      }
    }
    return;
  }
  auto f = payload_as<RealizerFeedback>(m);
  if (!f) return;
  if (f->kind == "blockProgress") {
    BlockTimes& b = block(f->block);
    if (f->id == f->block + ":start") b.start = t;
    if (f->id == f->block + ":end") b.end = t;
  } else if (f->kind == "syncPointProgress") {
    // id "block:behaviour:sync"
    const std::string prefix = f->block + ":";
    if (f->id.rfind(prefix, 0) != 0) return;
    const std::string rest = f->id.substr(prefix.size());
    const auto colon = rest.rfind(':');
    if (colon == std::string::npos) return;
    const std::string behaviour = rest.substr(0, colon), sync = rest.substr(colon + 1);
    // The latest request of that block and behaviour (a block sent again is a new instance).
    for (auto it = events_.rbegin(); it != events_.rend(); ++it) {
      if (it->block != f->block || it->id != behaviour) continue;
      if (sync == "start" && !it->start) it->start = t;
      if (sync == "end" && !it->end) it->end = t;
      break;
    }
  }
}

std::optional<double> BehaviourTrack::speech_start(const std::string& block) const {
  for (const auto& e : events_)
    if (e.block == block && e.element == "speech" && e.start) return e.start;
  return std::nullopt;
}

std::optional<double> BehaviourTrack::speech_end(const std::string& block) const {
  for (const auto& e : events_)
    if (e.block == block && e.element == "speech" && e.end) return e.end;
  for (const auto& b : blocks_)
    if (b.block == block && b.end) return b.end;
  return std::nullopt;
}

}  // namespace dubravka::kiosk
