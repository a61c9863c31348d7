// cgda/host_text.h: the words cgda-host prints about plugins and a host.
#include "cgda/host_text.h"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace cgda {
namespace {

std::string default_of(const KeySpec& k) {
  if (k.required) return "required";
  return k.default_value.empty() ? "none" : k.default_value;
}

}  // namespace

std::string plugin_list_text(const std::vector<FoundPlugin>& found) {
  std::string out;
  for (const FoundPlugin& p : found)
    out += fmt::format("{:<10} {:<16} {:<8} {}  {}\n", to_string(p.info.kind), p.name, p.version, p.library.string(),
                       p.description.summary);
  return out;
}

std::string plugin_table_text(PluginKind kind, const std::string& name) {
  switch (kind) {
    case PluginKind::feature: return "a [[features]] table";
    case PluginKind::simulator: return fmt::format("[simulator] (its own keys also in [simulator.{}])", name);
    case PluginKind::robot: return fmt::format("[robot] (its own keys also in [robot.{}])", name);
    case PluginKind::optimizer: return fmt::format("[optimizer] (its own keys also in [optimizer.{}])", name);
    case PluginKind::strategy: return fmt::format("[strategy] (its own keys also in [strategy.{}])", name);
    case PluginKind::world_object: return "its object table";
  }
  return "its table";
}

std::string describe_text(const FoundPlugin& p) {
  const PluginDescription& d = p.description;
  std::string out = fmt::format("{} {} {}\n", to_string(p.info.kind), p.name, p.version);
  out += fmt::format("  library  {}\n", p.library.string());
  out += fmt::format("  summary  {}\n", d.summary);
  out += fmt::format("  table    {}\n", plugin_table_text(p.info.kind, p.name));
  if (!d.gives.empty()) out += fmt::format("  gives    {}\n", fmt::join(d.gives, ", "));
  if (d.keys.empty()) return out + "  keys     none\n";
  std::size_t wk = 3, wt = 4, wd = 7, wu = 4;
  for (const KeySpec& k : d.keys) {
    wk = std::max(wk, k.name.size());
    wt = std::max(wt, k.type.size());
    wd = std::max(wd, default_of(k).size());
    wu = std::max(wu, k.unit.size());
  }
  out += "  keys:\n";
  out += fmt::format("    {:<{}}  {:<{}}  {:<{}}  {:<{}}  {}\n", "key", wk, "type", wt, "default", wd, "unit", wu,
                     "meaning");
  for (const KeySpec& k : d.keys)
    out += fmt::format("    {:<{}}  {:<{}}  {:<{}}  {:<{}}  {}\n", k.name, wk, k.type, wt, default_of(k), wd, k.unit, wu,
                       k.doc);
  return out;
}

std::string describe_markdown(const FoundPlugin& p) {
  std::string out = "| key | type | default | unit | meaning |\n| --- | --- | --- | --- | --- |\n";
  for (const KeySpec& k : p.description.keys) {
    std::string doc = k.doc;
    for (std::size_t i = 0; (i = doc.find('|', i)) != std::string::npos; i += 2) doc.replace(i, 1, "\\|");
    const std::string def = k.required ? "required" : k.default_value.empty() ? "none" : "`" + k.default_value + "`";
    out += fmt::format("| `{}` | `{}` | {} | {} | {} |\n", k.name, k.type, def, k.unit, doc);
  }
  return out;
}

std::string check_text(const std::string& config_file, const Host& host) {
  const ActionModel& model = host.model();
  std::string out = config_file + ": ok\n";
  out += fmt::format("  action     {}: {} intermediate goals x {} feature{} ({}), {}\n", host.action_name(), model.n(),
                     model.m(), model.m() == 1 ? "" : "s", fmt::join(model.feature_names, ", "), host.model_origin());
  for (const LoadedPlugin& p : host.loaded())
    out += fmt::format("  {:<10} {:<16} {:<8} {}  [{}]\n", to_string(p.kind), p.name, p.version, p.library.string(),
                       p.table);
  // Which path serves each feature in the mind (docs/plugins.md).
  for (const FeaturePath& f : host.feature_paths()) {
    std::string reads = "joints";
    if (f.needs.wrench) reads += ", wrench";
    if (f.needs.image) reads += ", camera image";
    if (f.needs.world) reads += ", world estimates";
    out += fmt::format("  mind       {:<16} {}  [{}]\n", fmt::format("{}", fmt::join(f.names, ", ")),
                       f.mind_by_simulator ? "from the simulator's state (fast path)"
                                           : fmt::format("by feature plugin '{}' from the sensed {}", f.plugin, reads),
                       f.table);
  }
  out += fmt::format("  threads    {} evaluating a generation's candidates  [optimizer]\n", host.threads());
  out += fmt::format("  seed       {}\n", host.seed());
  return out;
}

}  // namespace cgda
