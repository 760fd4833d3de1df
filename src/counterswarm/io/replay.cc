#include "counterswarm/io/replay.h"

#include <cmath>

#include <fmt/format.h>

#include "counterswarm/common/check.h"
#include "counterswarm/io/atomic_file.h"

namespace counterswarm::io {

using nlohmann::json;

json Replay::ToJson() const {
  json agents_j = json::array();
  for (const auto& a : agents) {
    agents_j.push_back({{"id", a.id}, {"team", a.team}, {"kind", a.kind}, {"radius", a.radius}});
  }
  json frames_j = {{"count", t.size()}, {"t", t}};
  for (const auto& [name, data] : frames) frames_j[name] = data;
  json j = {{"format", kReplayFormat},
          {"version", fmt::format("{}.{}", kReplayMajorVersion,
                                  links.empty() ? 1 : kReplayMinorVersion)},
          {"env", env},
          {"dt", dt},
          {"seed", seed},
          {"config", config},
          {"scene", scene},
          {"agents", agents_j},
          {"channels", channels},
          {"frames", frames_j},
          {"events", events},
          {"outcome", outcome},
          {"run", run}};
  if (!links.empty()) j["links"] = links;
  return j;
}

ReplayWriter::ReplayWriter(std::string env, double dt, uint64_t seed,
                           std::vector<ReplayAgent> agents) {
  replay_.env = std::move(env);
  replay_.dt = dt;
  replay_.seed = seed;
  replay_.agents = std::move(agents);
}

void ReplayWriter::AddChannel(const std::string& name, int dim) {
  ThrowUnless(replay_.t.empty(), "replay channel '{}' declared after the first frame", name);
  ThrowUnless(dim > 0, "replay channel '{}' needs dim > 0, got {}", name, dim);
  ThrowUnless(name != "count" && name != "t", "replay channel name '{}' is reserved", name);
  replay_.channels[name] = dim;
  replay_.frames[name];
}

void ReplayWriter::BeginFrame(double t) {
  replay_.t.push_back(t);
  replay_.events.push_back(json::array());
}

void ReplayWriter::Set(const std::string& name, std::span<const double> values) {
  auto it = replay_.channels.find(name);
  ThrowUnless(it != replay_.channels.end(), "replay channel '{}' was not declared", name);
  ThrowUnless(!replay_.t.empty(), "replay channel '{}' set before BeginFrame", name);
  const size_t expected = replay_.agents.size() * static_cast<size_t>(it->second);
  ThrowUnless(values.size() == expected, "replay channel '{}' got {} values, expected {}", name,
              values.size(), expected);
  auto& frames = replay_.frames[name];
  ThrowUnless(frames.size() + 1 == replay_.t.size(), "replay channel '{}' set twice in a frame",
              name);
  // Round to float precision in text: keeps files small, viewer needs no more.
  std::vector<double> v(values.begin(), values.end());
  for (auto& x : v) x = static_cast<double>(static_cast<float>(x));
  frames.push_back(std::move(v));
}

void ReplayWriter::AddEvent(json event) {
  ThrowUnless(!replay_.events.empty(), "replay event added before BeginFrame");
  ThrowUnless(event.is_object() && event.contains("type"),
              "replay event must be an object with a \"type\"");
  replay_.events.back().push_back(std::move(event));
}

void ReplayWriter::SetLinks(std::vector<std::vector<int32_t>> heard) {
  ThrowUnless(!replay_.t.empty(), "replay links set before BeginFrame");
  ThrowUnless(replay_.links.size() + 1 == replay_.t.size(),
              "replay links of frame {}: every frame from the first needs its links, once",
              replay_.t.size() - 1);
  const size_t n = replay_.agents.size();
  ThrowUnless(heard.size() == n, "replay links: {} agents' senders, expected {}", heard.size(), n);
  for (const auto& senders : heard) {
    for (int32_t j : senders) {
      ThrowUnless(j >= 0 && static_cast<size_t>(j) < n, "replay links: sender {} is no agent "
                  "(0..{})", j, n - 1);
    }
  }
  replay_.links.push_back(std::move(heard));
}

void ReplayWriter::Save(const std::filesystem::path& path) const {
  ThrowUnless(replay_.links.empty() || replay_.links.size() == replay_.t.size(),
              "replay links recorded for {} of {} frames", replay_.links.size(),
              replay_.t.size());
  for (const auto& [name, frames] : replay_.frames) {
    ThrowUnless(frames.size() == replay_.t.size(), "replay channel '{}' has {} frames, expected {}",
                name, frames.size(), replay_.t.size());
  }
  AtomicWriteFile(path, replay_.ToJson().dump() + "\n");
}

namespace {
template <typename T>
T Field(const json& j, const char* key, const char* what) {
  ThrowUnless(j.is_object() && j.contains(key), "replay: missing field '{}' ({})", key, what);
  try {
    return j.at(key).get<T>();
  } catch (const json::exception&) {
    throw Error(fmt::format("replay: field '{}' has the wrong type ({})", key, what));
  }
}
}  // namespace

Replay ReplayFromJson(const json& j) {
  ThrowUnless(j.is_object(), "replay: top level must be a JSON object");
  const auto format = Field<std::string>(j, "format", "\"counterswarm-replay\"");
  ThrowUnless(format == kReplayFormat, "replay: format is '{}', expected '{}'", format,
              kReplayFormat);
  const auto version = Field<std::string>(j, "version", "\"MAJOR.MINOR\"");
  int major = -1;
  try {
    major = std::stoi(version);
  } catch (const std::exception&) {
  }
  ThrowUnless(major >= 0, "replay: version '{}' is not MAJOR.MINOR", version);
  ThrowUnless(major <= kReplayMajorVersion,
              "replay: version {} is newer than this reader (major {}); update counterswarm",
              version, kReplayMajorVersion);
  Replay r;
  r.env = Field<std::string>(j, "env", "env name");
  r.dt = Field<double>(j, "dt", "seconds between frames");
  r.seed = Field<uint64_t>(j, "seed", "integer");
  r.config = j.value("config", json::object());
  r.scene = j.value("scene", json::object());
  const json& agents = j.at("agents");
  ThrowUnless(agents.is_array(), "replay: 'agents' must be an array");
  for (const auto& a : agents) {
    r.agents.push_back({Field<int>(a, "id", "agent id"), Field<int>(a, "team", "agent team"),
                        Field<std::string>(a, "kind", "agent kind"),
                        Field<double>(a, "radius", "agent radius, m")});
  }
  r.channels = Field<std::map<std::string, int>>(j, "channels", "name -> values per agent");
  const json& frames = j.contains("frames") ? j.at("frames") : json();
  ThrowUnless(frames.is_object(), "replay: missing object 'frames'");
  const auto count = Field<int64_t>(frames, "count", "frame count");
  r.t = Field<std::vector<double>>(frames, "t", "frame times");
  ThrowUnless(static_cast<int64_t>(r.t.size()) == count,
              "replay: frames.count is {} but frames.t has {} entries", count, r.t.size());
  for (const auto& [name, dim] : r.channels) {
    ThrowUnless(dim > 0, "replay: channel '{}' has dim {}, expected > 0", name, dim);
    auto data = Field<std::vector<std::vector<double>>>(frames, name.c_str(), "channel frames");
    ThrowUnless(static_cast<int64_t>(data.size()) == count,
                "replay: channel '{}' has {} frames, expected {}", name, data.size(), count);
    const size_t expected = r.agents.size() * static_cast<size_t>(dim);
    for (size_t f = 0; f < data.size(); ++f) {
      ThrowUnless(data[f].size() == expected,
                  "replay: channel '{}' frame {} has {} values, expected {} ({} agents x {})", name,
                  f, data[f].size(), expected, r.agents.size(), dim);
    }
    r.frames[name] = std::move(data);
  }
  if (j.contains("events")) {
    const json& ev = j.at("events");
    ThrowUnless(ev.is_array() && static_cast<int64_t>(ev.size()) == count,
                "replay: 'events' must be an array with one entry per frame ({})", count);
    for (const auto& e : ev) {
      ThrowUnless(e.is_array(), "replay: each frame's events must be an array");
      r.events.push_back(e);
    }
  } else {
    r.events.assign(static_cast<size_t>(count), json::array());
  }
  if (j.contains("links")) {  // 1.2: per frame, per agent, the senders it heard
    const json& links = j.at("links");
    ThrowUnless(links.is_array() && static_cast<int64_t>(links.size()) == count,
                "replay: 'links' must be an array with one entry per frame ({})", count);
    const size_t n = r.agents.size();
    for (size_t f = 0; f < links.size(); ++f) {
      ThrowUnless(links[f].is_array() && links[f].size() == n,
                  "replay: links frame {} must hold one array of senders per agent ({})", f, n);
      auto& frame = r.links.emplace_back();
      for (size_t i = 0; i < n; ++i) {
        ThrowUnless(links[f][i].is_array(), "replay: links frame {} agent {}: expected an array "
                    "of agent indices", f, i);
        auto& senders = frame.emplace_back();
        for (const json& s : links[f][i]) {
          ThrowUnless(s.is_number_integer() && s.get<int64_t>() >= 0 &&
                          s.get<int64_t>() < static_cast<int64_t>(n),
                      "replay: links frame {} agent {}: {} is no agent index (0..{})", f, i,
                      s.dump(), n - 1);
          senders.push_back(s.get<int32_t>());
        }
      }
    }
  }
  r.outcome = j.value("outcome", json::object());
  r.run = j.value("run", json::object());
  ThrowUnless(r.run.is_object(), "replay: 'run' must be an object");
  return r;
}

Replay LoadReplay(const std::filesystem::path& path) {
  const std::string text = ReadFile(path);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw Error(fmt::format("{}: not valid JSON: {}", path.string(), e.what()));
  }
  try {
    return ReplayFromJson(j);
  } catch (const json::exception& e) {
    throw Error(fmt::format("{}: malformed replay: {}", path.string(), e.what()));
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", path.string(), e.what()));
  }
}

}  // namespace counterswarm::io
