// cgda-view: a run in the browser (docs/viewer.md). Replays a report's moves
// in the config's mental simulation, or follows a run over DDS (--live), and
// serves the page that draws them on 127.0.0.1, or writes one frame of a
// replay as a PNG (--snapshot).
#include <iostream>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "cgda/atomic_file.h"
#include "cgda/error.h"
#include "cgda/host.h"
#include "cgda/input_file.h"
#include "cli.h"
#include "live.h"
#include "replay.h"
#include "server.h"
#include "signal_stop.h"
#include "snapshot.h"
#include "cgda/dds/run_publisher.h"
#include "cgda/dds/security.h"
#include "tool_participant.h"

namespace {

constexpr int kFailed = 1;  // the server could not start (a port in use)

bool is_loopback(const std::string& address) {
  return address.rfind("127.", 0) == 0 || address == "::1" || address == "localhost";
}

std::filesystem::path first_folder(std::initializer_list<const char*> candidates) {
  for (const char* c : candidates) {
    std::error_code ec;
    if (std::filesystem::is_directory(c, ec)) return c;
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Shows a run in a browser: the arm, the world's objects, the camera image, the action goal by goal. "
               "--report replays a finished run (cgda-host --report) in the config's mental simulation; --live "
               "follows one over DDS as it goes, reading only. Serves on 127.0.0.1 only unless --address says "
               "otherwise. With --snapshot, writes one frame of a replay as a PNG and exits."};
  cgda::cli::setup(app, "cgda-view");
  std::string config, report, snapshot, address = "127.0.0.1", web_root, three_root;
  int port = 8765, frame = -1, frames_per_move = 8, width = 960, height = 720;
  app.add_option("--config", config, "The config the run was made with (e.g. configs/paint.toml)")->required();
  bool live = false;
  std::optional<int> domain;
  std::string security_dir, identity;
  auto* report_option = app.add_option("--report", report, "The run's report (cgda-host --report FILE): replay it");
  auto* live_option = app.add_flag("--live", live,
                                   "Follow a run over DDS as it goes: the robot's joint states, the world's state, the "
                                   "camera, the host's progress and chosen moves (read only)");
  report_option->excludes(live_option);
  std::string world_topic;
  app.add_option("--world-topic", world_topic,
                 "--live: the world's drawable state (default: ROBOT/world for a dds_robot or teo robot, none for ros2: a real "
                 "world's state is what the camera shows; cgda-world playing a ROS 2 robot publishes teo/world)");
  app.add_option("--domain", domain, "DDS domain of --live (default: the config's [dds], env CGDA_DOMAIN, else 0)")
      ->check(CLI::Range(0, 232));
  cgda::dds::tools::add_security_options(app, security_dir, identity, "the config's [dds.security]", "tool");
  app.add_option("--port", port, "TCP port of the page (0: any free port, printed)")->check(CLI::Range(0, 65535));
  app.add_option("--address", address,
                 "Address to listen on; anything but a loopback address lets other machines see the run (warned)");
  app.add_option("--snapshot", snapshot, "Write one frame as a PNG to this file and exit (no server)");
  app.add_option("--frame", frame, "The frame --snapshot draws (default: the last)")->check(CLI::Range(0, 1 << 30));
  app.add_option("--size", width, "--snapshot's width in pixels (height: 3/4 of it)")->check(CLI::Range(160, 4096));
  app.add_option("--frames-per-move", frames_per_move, "Frames along each move")->check(CLI::Range(1, 100));
  app.add_option("--web-root", web_root, "The page's files (default: the installed or the source tree's)");
  app.add_option("--three-root", three_root, "Three.js (default: Debian's libjs-three, /usr/share/javascript/three)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  height = width * 3 / 4;
  if (report.empty() && !live) return cgda::cli::usage_error(app, "give --report FILE (a replay) or --live");
  if (live && !snapshot.empty()) return cgda::cli::usage_error(app, "--snapshot draws a replay: give --report");

  bool inputs_read = false;  // before: an error is the config's, the report's or an option's (exit 2)
  try {
    cgda::cli::SignalStop signals("cgda-view", "stopping");
    // The run's [dds] as the host reads it (the viewer's own participant,
    // for --live), then --domain and the security options over it.
    cgda::Config loaded = cgda::Config::load(config);
    cgda::dds::ParticipantOptions participant = cgda::dds::run_participant_options(loaded, "cgda");
    if (domain) participant.domain_id = domain;
    if (auto security = cgda::dds::SecurityFiles::from_options(security_dir, identity, "tool")) {
      participant.security = security;
    } else if (participant.security) {
      // The viewer only reads: under the config's [dds.security] (the
      // host's identity, which may command the arm) it joins with the same
      // folder's read-only tool identity.
      participant.security =
          cgda::dds::SecurityFiles::in_folder(participant.security->identity_certificate.parent_path(), "tool");
      participant.security->check(config + ": [dds.security], with the viewer's identity 'tool'");
    }
    participant.name = "cgda_view";
    cgda::HostOptions host_options;
    host_options.mind_only = true;  // never a robot's participant or command writer
    const cgda::Host host = cgda::Host::from_config(std::move(loaded), host_options);
    std::optional<cgda::view::Replay> replayed;
    std::unique_ptr<cgda::view::Live> following;
    if (live) {
      following = std::make_unique<cgda::view::Live>(host, participant, world_topic);
      std::cerr << fmt::format("cgda-view: following the run over DDS{}, reading only\n",
                               participant.security ? " as the security identity '" + participant.security->identity + "'"
                                                    : std::string());
    } else {
      const nlohmann::json run = cgda::view::read_report(report);
      cgda::view::ReplayOptions replay_options;
      replay_options.frames_per_move = frames_per_move;
      replay_options.camera_images = snapshot.empty();
      std::cerr << fmt::format("cgda-view: replaying {} moves of {} in the mind\n", run["steps"].size(),
                               host.action_name());
      replayed.emplace(cgda::view::build_replay(host, run, report, replay_options));
      for (const std::string& w : replayed->warnings) std::cerr << "cgda-view: warning: " << w << "\n";
    }

    if (!snapshot.empty()) {
      cgda::check_not_an_input(snapshot, cgda::inputs_read(), "--snapshot");
      const auto png = cgda::view::snapshot_png(*replayed, {width, height, frame});
      cgda::write_file_atomically(snapshot, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
      std::cerr << fmt::format("cgda-view: wrote {} ({}x{})\n", snapshot, width, height);
      return 0;
    }

    inputs_read = true;
    cgda::view::ServerOptions options;
    options.address = address;
    options.port = static_cast<std::uint16_t>(port);
    options.web_root = !web_root.empty() ? std::filesystem::path(web_root)
                                         : first_folder({CGDA_VIEW_SOURCE_WEB, CGDA_VIEW_INSTALLED_WEB});
    options.three_root = !three_root.empty() ? std::filesystem::path(three_root)
                                             : first_folder({"/usr/share/javascript/three"});
    if (options.web_root.empty() || !std::filesystem::exists(options.web_root / "index.html"))
      throw cgda::Error("the page's files (index.html) are found neither installed nor in the source tree: give "
                        "--web-root");
    if (options.three_root.empty() || !std::filesystem::exists(options.three_root / "build" / "three.module.js"))
      throw cgda::Error("three.js is not installed (Debian's libjs-three, scripts/install-deps.sh): give --three-root");
    if (!is_loopback(address))
      std::cerr << fmt::format("cgda-view: warning: listening on {}: other machines can see this run\n", address);

    const std::string session = nlohmann::json{{"mode", live ? "live" : "replay"}}.dump();
    const std::string document = replayed ? replayed->document.dump() : std::string();
    cgda::view::Server server(options, [&](const std::string& name) -> std::optional<cgda::view::Response> {
      if (name == "session") return cgda::view::Response{200, "application/json", session};
      if (following) {
        if (name != "camera/live.png") return std::nullopt;
        auto png = following->camera_png();
        if (!png) return std::nullopt;
        return cgda::view::Response{200, "image/png", std::move(*png)};
      }
      const cgda::view::Replay& replay = *replayed;
      if (name == "replay") return cgda::view::Response{200, "application/json", document};
      if (name.rfind("camera/", 0) == 0 && name.size() > 11 && name.ends_with(".png")) {
        const std::string digits = name.substr(7, name.size() - 11);
        if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos)
          return std::nullopt;
        const std::size_t k = std::stoul(digits);
        if (k >= replay.camera_png.size() || replay.camera_png[k].empty()) return std::nullopt;
        return cgda::view::Response{200, "image/png", replay.camera_png[k]};
      }
      return std::nullopt;
    });
    if (following) server.on_live([&](const cgda::view::Server::Send& send) { following->stream(send); });
    signals.on_stop([&](const std::string&) {
      if (following) following->stop();
      server.stop();
    });
    std::cout << "cgda-view: serving " << server.url() << " (Ctrl-C stops)" << std::endl;
    server.run();
    return signals.signal() != 0 ? 128 + signals.signal() : 0;
  } catch (const std::exception& e) {
    std::cerr << "cgda-view: error: " << e.what() << "\n";
    return inputs_read ? kFailed : cgda::cli::kUsageError;
  }
}
