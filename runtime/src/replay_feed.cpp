#include "replay_feed.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "diagnostics.hpp"
#include "recorder.hpp"
#include "servoflow/recording_source.hpp"

namespace servoflow {

namespace {

std::string node_names(const BuiltGraph& g, const std::vector<int>& nodes) {
  std::vector<std::string> names;
  for (int n : nodes) names.push_back(g.nodes[static_cast<std::size_t>(n)].spec->name);
  return join(names);
}

// A recorded row's line in its CSV (header first), or its message number in an MCAP file.
std::string row_name(const TopicRecording& r, std::size_t row) {
  const bool csv = r.file.size() > 4 && r.file.compare(r.file.size() - 4, 4, ".csv") == 0;
  return csv ? r.file + ":" + std::to_string(row + 2) : r.file + ": " + r.topic + " message " + std::to_string(row + 1);
}

}  // namespace

std::unique_ptr<ReplayFeed> ReplayFeed::load(BuiltGraph& g, const RunOptions& opt, std::vector<std::string>& notes) {
  auto feed = std::make_unique<ReplayFeed>();
  const std::string& path = opt.replay_recording;
  std::vector<std::string> all;
  for (const auto& n : g.nodes) all.push_back(n.spec->name);
  for (const auto& name : opt.replay_nodes) {
    auto it = std::find(all.begin(), all.end(), name);
    if (it == all.end())
      throw std::runtime_error("--replace " + name + ": graph '" + g.spec.name + "' has no such node; " + valid_list(name, all));
    const int index = static_cast<int>(it - all.begin());
    if (std::find(feed->nodes_.begin(), feed->nodes_.end(), index) == feed->nodes_.end()) feed->nodes_.push_back(index);
  }
  const RecordingSource src = open_recording(path);
  if (!src.graph.empty() && src.graph != g.spec.name)
    throw std::runtime_error(path + " is a recording of graph '" + src.graph + "'" +
                             (src.graph_file.empty() ? "" : " (" + src.graph_file + ")") + ", not of '" + g.spec.name +
                             "' (" + opt.graph_file + "); replay it through the graph it was recorded from");
  if (feed->nodes_.empty()) {
    notes.push_back("nothing replaced: the graph runs as `servoflow run` would (the recording is only checked)");
    return feed;
  }

  auto is_replaced = [&](int node) { return feed->replaced(node); };
  std::vector<std::string> wanted;
  std::int64_t last = -1;
  for (int ni : feed->nodes_) {
    const BuiltNode& n = g.nodes[static_cast<std::size_t>(ni)];
    std::vector<int> outs;
    for (const auto& port : n.outputs) {
      if (port.topic.empty()) {
        outs.push_back(-1);
        continue;
      }
      const TopicInfo* info = g.topic(port.topic);
      std::vector<std::string> readers;
      for (const auto& [ri, pi] : info->readers) {
        (void)pi;
        if (!is_replaced(ri)) readers.push_back(g.nodes[static_cast<std::size_t>(ri)].spec->name);
      }
      if (!src.has(port.topic)) {
        if (!readers.empty())
          throw std::runtime_error(path + " has no topic " + port.topic + ", which the replaced node '" + n.spec->name +
                                   "' writes and " + join(readers) + " read" + (readers.size() == 1 ? "s" : "") +
                                   "; recorded: " + join(src.topics) +
                                   " (record every topic the replaced nodes write: run --record without --record-topic)");
        notes.push_back(port.topic + " (" + n.spec->name + "." + port.spec.name + ") is not recorded and nobody reads it: not fed");
        outs.push_back(-1);
        continue;
      }
      auto t = std::make_unique<Topic>();
      t->name = port.topic;
      t->type = port.spec.type;
      t->rec = src.read(port.topic);
      std::vector<std::string> expected;
      field_names(port.spec.type, port.spec.size, port.spec.aux_size, expected);
      if (t->rec.fields != expected)
        throw std::runtime_error(path + ": " + port.topic + " was recorded with fields " + join(t->rec.fields) + "; node '" +
                                 n.spec->name + "' port " + port.spec.name + " writes " + message_type_name(port.spec.type) +
                                 "[" + std::to_string(port.spec.size) + "] with fields " + join(expected) +
                                 " (a recording of another version of the graph?)");
      // Samples are fed at the instant of their stamp (the node's ticks, and a realtime driver's
      // safe-state samples between them): every stamp must be an instant of this clock.
      const std::int64_t base = g.base_period_ns;
      for (std::size_t i = 0; i < t->rec.rows(); ++i) {
        const std::int64_t s = t->rec.t_ns[i];
        if (s < 0 || s % base != 0)
          throw std::runtime_error(row_name(t->rec, i) + ": t = " + stamp_text(s) + " s is not an instant of graph '" +
                                   g.spec.name + "' (every " + stamp_text(base) + " s from 0): recorded with another " +
                                   "clock.period? replay with --set clock.period= the recorded one");
        if (i > 0 && s < t->rec.t_ns[i - 1])
          throw std::runtime_error(row_name(t->rec, i) + ": t = " + stamp_text(s) + " s is earlier than the row before; a " +
                                   "recording is in time order");
      }
      t->row.resize(expected.size());
      if (t->rec.rows() == 0) {
        notes.push_back(port.topic + " has no recorded samples: its readers see no data");
      } else {
        last = std::max(last, t->rec.t_ns.back());
        if (t->rec.t_ns.front() > 0)
          notes.push_back(port.topic + " starts at t = " + stamp_text(t->rec.t_ns.front()) + " s: no data before");
      }
      wanted.push_back(port.topic);
      outs.push_back(static_cast<int>(feed->topics_.size()));
      feed->topics_.push_back(std::move(t));
    }
    feed->outputs_.push_back(std::move(outs));
  }
  notes.push_back("replaced: " + node_names(g, feed->nodes_) + "; fed from " + src.file + " (" + src.format +
                  "): " + join(wanted));
  if (last >= 0 && last < g.spec.clock.duration_ns) {
    notes.push_back("the recording ends at t = " + stamp_text(last) + " s: the replay stops there (the graph's clock.duration is " +
                    stamp_text(g.spec.clock.duration_ns) + " s)");
    g.spec.clock.duration_ns = last;
  }
  // Open loops: what the replaced nodes read from the nodes that now run.
  std::vector<std::string> open;
  for (int ni : feed->nodes_) {
    const BuiltNode& n = g.nodes[static_cast<std::size_t>(ni)];
    for (const auto& port : n.inputs) {
      if (port.topic.empty()) continue;
      const TopicInfo* info = g.topic(port.topic);
      if (info && info->writer >= 0 && !is_replaced(info->writer))
        open.push_back(n.spec->name + " read " + port.topic + " (now from " +
                       g.nodes[static_cast<std::size_t>(info->writer)].spec->name + ")");
    }
  }
  if (open.empty())
    notes.push_back("no loop is opened: the replaced nodes read nothing that the running nodes write");
  else
    notes.push_back("open loop: " + join(open) + ". Their recorded outputs are fed as they were recorded, whatever the " +
                    "running nodes now send them: a changed controller does not move the recorded plant, and a loop "
                    "closed through the replaced nodes (or a real rig) is not re-simulated. Outputs of the running nodes "
                    "are what they compute from the recorded inputs.");
  return feed;
}

bool ReplayFeed::replaced(int node) const { return std::find(nodes_.begin(), nodes_.end(), node) != nodes_.end(); }

ReplayFeed::Topic* ReplayFeed::topic(int node, std::size_t output) {
  auto it = std::find(nodes_.begin(), nodes_.end(), node);
  if (it == nodes_.end()) return nullptr;
  const auto& outs = outputs_[static_cast<std::size_t>(it - nodes_.begin())];
  if (output >= outs.size() || outs[output] < 0) return nullptr;
  return topics_[static_cast<std::size_t>(outs[output])].get();
}

bool ReplayFeed::next_at(Topic& t, std::int64_t stamp, SlotBase& slot) {
  if (t.next >= t.rec.rows() || t.rec.t_ns[t.next] != stamp) return false;
  for (std::size_t k = 0; k < t.row.size(); ++k) t.row[k] = t.rec.values[k][t.next];
  set_field_values(t.type, slot, t.row);
  slot.stamp_ns = stamp;
  slot.seq = t.rec.seq.empty() ? slot.seq + 1 : t.rec.seq[t.next];
  ++t.next;
  return true;
}

}  // namespace servoflow
