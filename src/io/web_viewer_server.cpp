// The viewer page's HTTP server (Boost.Beast, synchronous, a thread a connection): loopback only,
// GET and HEAD of the page's own files, nothing else.
#include "penumbra/io/web_viewer.hpp"

#include "penumbra/scene/diagnostic.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <memory>
#include <thread>

namespace penumbra {

namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using Files = std::vector<ViewerFile>;

/// The file a request target names ("/" is index.html; a query string is ignored), or null.
const ViewerFile* find(const Files& files, beast::string_view target) {
  std::string_view path(target.data(), target.size());
  path = path.substr(0, path.find_first_of("?#"));
  if (path == "/") path = "/index.html";
  if (path.empty() || path.front() != '/') return nullptr;
  path.remove_prefix(1);
  for (const ViewerFile& f : files)
    if (f.name == path) return &f;
  return nullptr;
}

http::response<http::string_body> answer(const Files& files, const http::request<http::string_body>& request) {
  http::response<http::string_body> response;
  response.version(request.version());
  response.keep_alive(request.keep_alive());
  response.set(http::field::server, "penumbra view");
  response.set(http::field::cache_control, "no-store");
  const bool head = request.method() == http::verb::head;
  if (request.method() != http::verb::get && !head) {
    response.result(http::status::method_not_allowed);
    response.set(http::field::allow, "GET, HEAD");
    response.set(http::field::content_type, "text/plain");
    response.body() = "only GET and HEAD\n";
    response.prepare_payload();
    return response;
  }
  const ViewerFile* file = find(files, request.target());
  if (!file) {
    response.result(http::status::not_found);
    response.set(http::field::content_type, "text/plain");
    response.body() = "not a file of this page\n";
    response.prepare_payload();
    if (head) response.body().clear();
    return response;
  }
  response.result(http::status::ok);
  response.set(http::field::content_type, file->content_type);
  if (head) {
    response.content_length(file->bytes.size());
  } else {
    response.body() = file->bytes;
    response.prepare_payload();
  }
  return response;
}

void session(tcp::socket socket, const std::shared_ptr<const Files>& files) {
  beast::error_code ec;
  beast::flat_buffer buffer;
  for (;;) {
    http::request<http::string_body> request;
    http::read(socket, buffer, request, ec);
    if (ec) break; // end of stream, or a request that is not HTTP: drop the connection
    http::response<http::string_body> response = answer(*files, request);
    http::write(socket, response, ec);
    if (ec || !response.keep_alive()) break;
  }
  socket.shutdown(tcp::socket::shutdown_send, ec);
}

} // namespace

void serve_viewer_page(std::vector<ViewerFile> files, std::uint16_t port,
                       const std::function<void(std::uint16_t)>& on_listening) {
  const auto shared = std::make_shared<const Files>(std::move(files));
  net::io_context context{1};
  tcp::acceptor acceptor{context};
  const tcp::endpoint endpoint{net::ip::make_address_v4("127.0.0.1"), port};
  try {
    acceptor.open(endpoint.protocol());
    acceptor.set_option(net::socket_base::reuse_address(true));
    acceptor.bind(endpoint);
    acceptor.listen();
  } catch (const boost::system::system_error& e) {
    throw InputError(FileLoc{"penumbra view", 0, 0}, "bad_option",
                     "--serve: cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + e.code().message());
  }
  on_listening(acceptor.local_endpoint().port());
  for (;;) {
    tcp::socket socket{context};
    beast::error_code ec;
    acceptor.accept(socket, ec);
    if (ec) continue;
    std::thread(session, std::move(socket), shared).detach();
  }
}

} // namespace penumbra
