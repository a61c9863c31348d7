#include "server.h"

#include <sys/socket.h>
#include <sys/time.h>

#include <condition_variable>
#include <map>
#include <fstream>
#include <iterator>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>  // before Boost.Asio 1.74, which uses std::exchange without it

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <fmt/format.h>

#include "cgda/error.h"

namespace cgda::view {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

constexpr std::uintmax_t kMaxFileBytes = 16u << 20;
constexpr int kIdleSeconds = 20;  // a connection that sends nothing for this long is closed

// The file under `root` that `relative` names, or nullopt when it is not a
// regular file inside root (no "..", no way out by a link).
std::optional<std::filesystem::path> file_under(const std::filesystem::path& root, const std::string& relative) {
  if (root.empty() || relative.find("..") != std::string::npos || relative.find('\\') != std::string::npos ||
      relative.find('%') != std::string::npos)
    return std::nullopt;
  std::error_code ec;
  const auto base = std::filesystem::canonical(root, ec);
  if (ec) return std::nullopt;
  const auto file = std::filesystem::canonical(base / relative, ec);
  if (ec || !std::filesystem::is_regular_file(file, ec)) return std::nullopt;
  const std::string b = base.string() + "/", f = file.string();
  if (f.compare(0, b.size(), b) != 0) {
    // Debian's libjs-three links its files into its own folder tree: a link
    // is taken when it stays in /usr/share/javascript.
    if (f.rfind("/usr/share/javascript/", 0) != 0) return std::nullopt;
  }
  if (std::filesystem::file_size(file, ec) > kMaxFileBytes) return std::nullopt;
  return file;
}

std::string read_all(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

std::string content_type_of(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  return "application/octet-stream";
}

struct Server::Impl {
  ServerOptions options;
  std::function<std::optional<Response>(const std::string&)> api;
  std::function<void(const Send&)> live;
  asio::io_context io;
  tcp::acceptor acceptor{io};
  std::uint16_t port = 0;
  std::mutex mutex;
  std::condition_variable idle;
  int connections = 0;
  std::map<std::uint64_t, int> open_sockets;  // connection -> its socket, shut down by stop()
  std::uint64_t next_connection = 0;
  bool stopped = false;

  bool host_allowed(const std::string& host) const {
    const std::string p = std::to_string(port);
    return host == options.address + ":" + p || host == "localhost:" + p || host == "127.0.0.1:" + p;
  }
  bool origin_allowed(const std::string& origin) const {
    const std::string p = std::to_string(port);
    return origin == "http://" + options.address + ":" + p || origin == "http://localhost:" + p ||
           origin == "http://127.0.0.1:" + p;
  }

  // Why a request is refused whatever it asks for, or nullopt.
  std::optional<Response> refusal(const http::request<http::string_body>& req) const {
    if (req.method() != http::verb::get && req.method() != http::verb::head)
      return Response{405, "text/plain", "only GET and HEAD\n"};
    const std::string host(req[http::field::host]);
    if (!host_allowed(host)) return Response{403, "text/plain", "this viewer answers only for its own address\n"};
    if (req.count(http::field::origin) && !origin_allowed(std::string(req[http::field::origin])))
      return Response{403, "text/plain", "requests from other origins are refused\n"};
    return std::nullopt;
  }

  Response answer(const http::request<http::string_body>& req) const {
    if (auto refused = refusal(req)) return *refused;
    std::string target(req.target());
    if (const auto q = target.find('?'); q != std::string::npos) target.resize(q);
    if (target.rfind("/api/", 0) == 0) {
      if (auto r = api(target.substr(5))) return *r;
      return {404, "text/plain", "no such data\n"};
    }
    std::optional<std::filesystem::path> file;
    if (target == "/" || target == "/index.html") file = file_under(options.web_root, "index.html");
    else if (target.rfind("/three/", 0) == 0) file = file_under(options.three_root, target.substr(7));
    else if (target.size() > 1) file = file_under(options.web_root, target.substr(1));
    if (!file) return {404, "text/plain", "not found\n"};
    return {200, content_type_of(*file), read_all(*file)};
  }

  void serve(tcp::socket socket) {
    const int fd = socket.native_handle();
    std::uint64_t id = 0;
    {
      std::lock_guard lock(mutex);
      id = ++next_connection;
      if (!stopped) open_sockets.emplace(id, fd);
      else ::shutdown(fd, SHUT_RDWR);
    }
    try {
      timeval tv{kIdleSeconds, 0};
      setsockopt(socket.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
      setsockopt(socket.native_handle(), SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
      beast::flat_buffer buffer;
      for (;;) {
        http::request_parser<http::string_body> parser;
        parser.header_limit(16 * 1024);
        parser.body_limit(64 * 1024);
        beast::error_code ec;
        http::read(socket, buffer, parser, ec);
        if (ec) break;
        const auto& req = parser.get();
        if (websocket::is_upgrade(req) && req.target() == "/api/live" && live && !refusal(req)) {
          stream_live(std::move(socket), req);
          break;  // the socket is the WebSocket's now
        }
        const Response r = answer(req);
        http::response<http::string_body> res{static_cast<http::status>(r.status), req.version()};
        res.set(http::field::server, "cgda-view");
        res.set(http::field::content_type, r.content_type);
        res.set(http::field::cache_control, "no-store");
        res.set("X-Content-Type-Options", "nosniff");
        res.set("Content-Security-Policy",
                "default-src 'self'; img-src 'self' data: blob:; style-src 'self' 'unsafe-inline'");
        res.keep_alive(req.keep_alive());
        if (req.method() == http::verb::head) {
          res.content_length(r.body.size());
        } else {
          res.body() = r.body;
          res.prepare_payload();
        }
        http::write(socket, res, ec);
        if (ec || !res.keep_alive()) break;
      }
      beast::error_code ignored;
      socket.shutdown(tcp::socket::shutdown_both, ignored);
    } catch (...) {
      // A connection's failure ends that connection only.
    }
    std::lock_guard lock(mutex);
    open_sockets.erase(id);
  }

  void finished() {
    std::lock_guard lock(mutex);
    --connections;
    idle.notify_all();
  }

  void stream_live(tcp::socket socket, const http::request<http::string_body>& req) {
    websocket::stream<tcp::socket> ws(std::move(socket));
    beast::error_code ec;
    ws.accept(req, ec);
    if (ec) return;
    ws.text(true);
    live([&](const std::string& message) {
      beast::error_code write_error;
      ws.write(asio::buffer(message), write_error);
      return !write_error;
    });
    ws.close(websocket::close_code::going_away, ec);
  }

  void accept_next() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (ec) return;  // closed by stop()
      {
        std::lock_guard lock(mutex);
        if (connections >= options.max_connections) {
          beast::error_code ignored;
          socket.close(ignored);
          accept_next();
          return;
        }
        ++connections;
      }
      // The socket (and whatever serve() moves it into) is destroyed before
      // the connection is counted out: the destructor may destroy the
      // io_context, whose services a socket's destructor still uses, as
      // soon as the count is 0.
      auto* raw = new tcp::socket(std::move(socket));
      std::thread([this, raw] {
        {
          std::unique_ptr<tcp::socket> mine(raw);
          serve(std::move(*mine));
        }
        finished();
      }).detach();
      accept_next();
    });
  }
};

Server::Server(ServerOptions options, std::function<std::optional<Response>(const std::string&)> api)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  impl_->api = std::move(api);
  beast::error_code ec;
  const auto address = asio::ip::make_address(impl_->options.address, ec);
  if (ec) throw Error(fmt::format("--address '{}': not an IP address", impl_->options.address));
  const tcp::endpoint endpoint(address, impl_->options.port);
  impl_->acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl_->acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) impl_->acceptor.bind(endpoint, ec);
  if (!ec) impl_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec)
    throw Error(fmt::format("cannot listen on {}:{}: {} (--port picks another port; 0 takes any free one)",
                            impl_->options.address, impl_->options.port, ec.message()));
  impl_->port = impl_->acceptor.local_endpoint().port();
}

Server::~Server() {
  stop();
  bool idle = false;
  {
    std::unique_lock lock(impl_->mutex);
    idle = impl_->idle.wait_for(lock, std::chrono::seconds(kIdleSeconds + 5), [&] { return impl_->connections == 0; });
  }
  // A connection still running past its idle timeout would use what the
  // destructor frees: leave it to the process's exit instead.
  if (!idle) (void)impl_.release();
}

void Server::on_live(std::function<void(const Send&)> stream) { impl_->live = std::move(stream); }

std::uint16_t Server::port() const { return impl_->port; }
std::string Server::url() const {
  const std::string host = impl_->options.address.find(':') != std::string::npos ? "[" + impl_->options.address + "]"
                                                                                   : impl_->options.address;
  return fmt::format("http://{}:{}/", host, impl_->port);
}

void Server::run() {
  impl_->accept_next();
  impl_->io.run();
}

void Server::stop() {
  {
    // A page keeps its connections open: end them, so that what they wait
    // for returns now rather than at the idle timeout.
    std::lock_guard lock(impl_->mutex);
    impl_->stopped = true;
    for (const auto& [id, fd] : impl_->open_sockets) ::shutdown(fd, SHUT_RDWR);
  }
  asio::post(impl_->io, [this] {
    beast::error_code ignored;
    impl_->acceptor.close(ignored);
    impl_->io.stop();
  });
}

}  // namespace cgda::view
