// The viewer's web server (Boost.Beast): the page's static files, Debian's
// three.js, and the data of the session under /api/. It listens on one
// address (127.0.0.1 unless told otherwise) and answers only requests whose
// Host names that address or localhost with its port, and whose Origin,
// when a browser sends one, is the page's own: another site open in the
// same browser cannot read the run, nor reach it through a DNS name that
// points at 127.0.0.1.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace cgda::view {

struct Response {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
};

struct ServerOptions {
  std::string address = "127.0.0.1";
  std::uint16_t port = 8765;  // 0: any free port (port() tells which)
  std::filesystem::path web_root;    // index.html, app.js, style.css
  std::filesystem::path three_root;  // served at /three/
  int max_connections = 32;
};

class Server {
 public:
  // GET /api/NAME is answered by `api(NAME)` (nullopt: 404). Binds at once:
  // a port in use is a cgda::Error naming it.
  Server(ServerOptions options, std::function<std::optional<Response>(const std::string&)> api);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // A WebSocket at /api/live (same Host and Origin rules): `stream` runs on
  // the connection's own thread with a `send` that writes one text message
  // and returns false once the page is gone; it returns when it is done.
  using Send = std::function<bool(const std::string&)>;
  void on_live(std::function<void(const Send&)> stream);

  std::uint16_t port() const;
  std::string url() const;  // http://ADDRESS:PORT/
  // Serves until stop() (thread-safe) is called.
  void run();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The file's type for Content-Type, by its extension.
std::string content_type_of(const std::filesystem::path& file);

}  // namespace cgda::view
