#include "serve/service.hpp"

#include <arpa/inet.h>
#include <malloc.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <functional>
#include <mutex>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "core/clock.hpp"
#include "core/version.hpp"
#include "serve/plan_job.hpp"
#include "serve/work_queue.hpp"

namespace graspcell {
namespace fs = std::filesystem;
using nlohmann::json;

void set_listen(ServeOptions& options, const std::string& listen) {
  const std::size_t colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == listen.size())
    throw InputError("", 0, "--listen", "'" + listen + "' is not HOST:PORT (IPv6: [ADDRESS]:PORT)");
  std::string host = listen.substr(0, colon);
  if (host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  const std::string port = listen.substr(colon + 1);
  if (port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos || std::stoi(port) > 65535)
    throw InputError("", 0, "--listen", "port '" + port + "' is not in [0, 65535]");
  options.host = host;
  options.port = std::stoi(port);
}

bool is_loopback(const std::string& host) {
  if (host == "localhost") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, host.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  return inet_pton(AF_INET6, host.c_str(), &v6) == 1 && IN6_IS_ADDR_LOOPBACK(&v6);
}

void validate(const ServeOptions& o) {
  const auto check = [](bool ok, const char* option, const std::string& message) {
    if (!ok) throw InputError("", 0, option, message);
  };
  check(o.port >= 0 && o.port <= 65535, "--listen", "port must be in [0, 65535]");
  check(o.workers >= 1, "--workers", "must be >= 1");
  check(o.queue >= 0, "--queue", "must be >= 0");
  check(o.max_body_bytes >= 1, "max_body_bytes", "must be >= 1");
  check(o.limits.max_image_pixels >= 1 && o.limits.max_image_pixels <= Limits::max_image_pixels, "max_image_pixels",
        "must be in [1, " + std::to_string(Limits::max_image_pixels) + "]");
  check(o.limits.max_top_k >= 1, "max_top_k", "must be >= 1");
  check(o.deadline_s > 0, "deadline_s", "must be > 0");
  check(o.retry_after_s >= 0, "retry_after_s", "must be >= 0");
  check(o.read_timeout_s >= 1, "read_timeout_s", "must be >= 1");
  check(is_loopback(o.host) || o.token_file.has_value(), "--listen",
        "'" + o.host + "' is not a loopback address: serving beyond this machine needs --token-file");
}

namespace {

/// The token file's first line, without trailing white space; it must not be empty.
std::string read_token(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, "--token-file", "cannot open the file");
  std::string token;
  std::getline(in, token);
  token.erase(token.find_last_not_of(" \t\r\n") + 1);
  if (token.empty()) throw InputError(file, 1, "--token-file", "the token (the file's first line) is empty");
  return token;
}

/// Equal strings, in a time that depends on their lengths only.
bool equal_in_constant_time(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i)
    diff |= static_cast<unsigned char>((i < a.size() ? a[i] : 0) ^ (i < b.size() ? b[i] : 0));
  return diff == 0;
}

void answer(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

void answer(httplib::Response& res, const Answer& a) { answer(res, a.status, a.body); }

void unauthorised(httplib::Response& res) {
  res.set_header("WWW-Authenticate", "Bearer");
  res.set_header("Connection", "close");
  answer(res, 401, error_body("missing or wrong bearer token (Authorization: Bearer TOKEN)", "Authorization"));
}

/// When this thread's request arrived (the access log's ms): httplib runs a
/// request's routing and its logger on one thread.
thread_local std::chrono::steady_clock::time_point request_start;

/// This thread's request's Content-Type, taken out of its headers before
/// routing: httplib 0.11.4 cuts a multipart/form-data body a byte at a time
/// (about a third of the exchange), so the service reads the body as bytes
/// and cuts it itself (parse_form_data).
thread_local std::string request_content_type;

}  // namespace

struct Service::Impl {
  Impl(ServeOptions o, LoopInputs c, std::ostream& log)
      : options(std::move(o)), cell(std::move(c)), access_log(log), queue(options.workers, options.queue) {}

  void routes();
  bool authorised(const httplib::Request& req) const;
  void log(const httplib::Request& req, const httplib::Response& res);
  /// The work of one POST: run on a worker's loop, it gives the answer; it
  /// stops early (Cancelled) once its token is set.
  using Job = std::function<Answer(Loop&, std::shared_ptr<const CancelToken>)>;
  /// A POST of multipart parts: authorised, admitted (429 when full), its
  /// parts read (413 over max_body_bytes), made into a job by `decode`
  /// (InputError: 400 or 413), run on a worker within the deadline (504,
  /// and the job cancelled).
  void post(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader,
            const std::function<Job(std::vector<FormPart>)>& decode);
  /// The body, reading at most max_body_bytes (too_large: it had more).
  bool read_body(const httplib::Request& req, const httplib::ContentReader& reader, std::string& body,
                 bool& too_large) const;

  const ServeOptions options;
  LoopInputs cell;
  std::string token;  ///< empty: no token required
  std::ostream& access_log;
  std::mutex log_mutex;
  std::atomic<long> next_id{1};
  std::atomic<bool> stopping{false};
  std::mutex serve_mutex;
  bool serving = false;                ///< under serve_mutex: serve() has begun
  std::atomic<bool> returned{false};   ///< serve()'s listen has returned
  WorkQueue queue;
  httplib::Server server;
};

bool Service::Impl::authorised(const httplib::Request& req) const {
  if (token.empty()) return true;
  const std::string header = req.get_header_value("Authorization");
  const std::string scheme = "Bearer ";
  return header.compare(0, scheme.size(), scheme) == 0 && equal_in_constant_time(header.substr(scheme.size()), token);
}

void Service::Impl::log(const httplib::Request& req, const httplib::Response& res) {
  // Every answer has an id (pre-routing), except one httplib refused before routing.
  const std::string id = res.get_header_value("X-Request-Id");
  const json line = {{"id", id.empty() ? json(nullptr) : json(std::stol(id))},
                     {"method", req.method},
                     {"route", req.path},
                     {"status", res.status},
                     {"ms", ms_since(request_start)}};
  const std::lock_guard<std::mutex> lock(log_mutex);
  access_log << line.dump() << std::endl;
}

bool Service::Impl::read_body(const httplib::Request& req, const httplib::ContentReader& reader, std::string& body,
                              bool& too_large) const {
  const auto limit = static_cast<std::size_t>(options.max_body_bytes);
  // httplib has refused a Content-Length over the limit already.
  const std::string declared = req.get_header_value("Content-Length");
  if (!declared.empty() && declared.size() < 20 && declared.find_first_not_of("0123456789") == std::string::npos)
    body.reserve(std::min<std::size_t>(std::stoull(declared), limit));
  return reader([&](const char* data, std::size_t length) {
    if (body.size() + length > limit) {
      too_large = true;
      return false;
    }
    body.append(data, length);
    return true;
  });
}

void Service::Impl::post(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader,
                         const std::function<Job(std::vector<FormPart>)>& decode) {
  const auto admitted = std::chrono::steady_clock::now();
  std::shared_ptr<WorkQueue::Ticket> ticket = queue.admit();
  // A refused request's body is read and dropped (no memory kept): a client
  // still sending cannot read an answer from a connection closed under it.
  const auto refuse = [&] {
    reader([](const char*, std::size_t) { return true; });
    res.set_header("Connection", "close");
  };
  if (!authorised(req)) {
    refuse();
    unauthorised(res);
    return;
  }
  if (!ticket) {
    refuse();
    res.set_header("Retry-After", std::to_string(options.retry_after_s));
    answer(res, 429, error_body("busy: " + std::to_string(options.workers + options.queue) +
                                " requests are admitted already; retry later"));
    return;
  }
  const std::optional<std::string> boundary = form_data_boundary(request_content_type);
  if (!boundary) {
    refuse();
    answer(res, 400, error_body("expected a multipart/form-data body with a boundary", "Content-Type"));
    return;
  }
  std::vector<FormPart> parts;
  {
    std::string body;  // freed once cut into parts
    bool too_large = false;
    if (!read_body(req, reader, body, too_large)) {
      res.set_header("Connection", "close");
      if (too_large || res.status == 413)
        answer(res, 413, error_body("body larger than " + std::to_string(options.max_body_bytes) + " bytes"));
      else
        answer(res, 400, error_body("the body was cut short or could not be read"));
      return;
    }
    try {
      parts = parse_form_data(body, *boundary);
    } catch (const InputError& e) {
      answer(res, input_error_answer(e));
      return;
    }
  }
  Job job;
  try {
    job = decode(std::move(parts));
  } catch (const InputError& e) {
    answer(res, input_error_answer(e));
    return;
  }
  const auto deadline = admitted + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                       std::chrono::duration<double>(options.deadline_s));
  // The job owns what it touches (the request, its answer and its token;
  // the cell outlives the queue): past the deadline it runs on after this
  // returns, until its next cancellation point.
  auto done = std::make_shared<Answer>();
  auto cancel = std::make_shared<CancelToken>();
  const bool answered = queue.run(
      std::move(ticket), [job = std::move(job), done, cancel](Loop& loop) { *done = job(loop, cancel); }, deadline);
  if (!answered) {
    cancel->cancel();
    answer(res, 504, error_body("not answered within the deadline of " + detail::fmt(options.deadline_s) + " s"));
    return;
  }
  answer(res, *done);
}

void Service::Impl::routes() {
  server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    request_start = std::chrono::steady_clock::now();
    res.set_header("X-Request-Id", std::to_string(next_id++));
    // The Request is httplib's own, non-const, and its ContentReader reads
    // the header when called: without it, the body comes as plain bytes.
    auto& headers = const_cast<httplib::Headers&>(req.headers);
    request_content_type = req.get_header_value("Content-Type");
    headers.erase("Content-Type");
    // A POST checks the token itself, once it can drop the body.
    if (authorised(req) || (req.method == "POST" && (req.path == "/v1/plan" || req.path == "/v1/execute")))
      return httplib::Server::HandlerResponse::Unhandled;
    unauthorised(res);
    return httplib::Server::HandlerResponse::Handled;
  });
  server.set_logger([this](const httplib::Request& req, const httplib::Response& res) { log(req, res); });
  server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    const std::string error = res.status == 404   ? "no such route: " + req.method + " " + req.path
                              : res.status == 413 ? std::string("request body too large")
                                                  : "HTTP status " + std::to_string(res.status);
    answer(res, res.status, error_body(error));
  });
  server.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr e) {
    std::string what = "unknown exception";
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      what = x.what();
    } catch (...) {
    }
    answer(res, 500, error_body("internal failure: " + what));
  });
  server.Get("/v1/health", [this](const httplib::Request&, httplib::Response& res) {
    const WorkQueue::Stats s = queue.stats();
    answer(res, 200, {{"status", stopping ? "stopping" : "ok"}, {"workers", s.workers}, {"capacity", s.capacity},
                      {"admitted", s.admitted}, {"running", s.running}});
  });
  server.Get("/v1/version", [](const httplib::Request&, httplib::Response& res) {
    answer(res, 200, {{"graspcell", version()}, {"revision", git_revision()}, {"api", "v1"},
                      {"cpp_httplib", CPPHTTPLIB_VERSION}});
  });
  server.Get("/v1/grippers", [this](const httplib::Request&, httplib::Response& res) {
    json grippers = json::array();
    for (const GripperSpec& g : cell.grippers)
      grippers.push_back({{"name", g.name}, {"opening_min", g.opening_min}, {"opening_max", g.opening_max},
                          {"finger_width", g.finger_width}, {"finger_thickness", g.finger_thickness},
                          {"finger_length", g.finger_length}, {"finger_force", g.finger_force}});
    answer(res, 200, {{"grippers", grippers}});
  });
  const LoopInputs& cell_inputs = cell;  // outlives the queue and its jobs
  server.Post("/v1/plan", [this, &cell_inputs](const httplib::Request& req, httplib::Response& res,
                                               const httplib::ContentReader& reader) {
    post(req, res, reader, [&](std::vector<FormPart> parts) -> Job {
      auto request = std::make_shared<const PlanRequest>(decode_plan_request(std::move(parts), options.limits));
      return [request, &cell_inputs](Loop& loop, std::shared_ptr<const CancelToken> cancel) {
        return run_plan(*request, cell_inputs, loop, std::move(cancel));
      };
    });
  });
  server.Post("/v1/execute", [this, &cell_inputs](const httplib::Request& req, httplib::Response& res,
                                                  const httplib::ContentReader& reader) {
    post(req, res, reader, [&](std::vector<FormPart> parts) -> Job {
      auto request = std::make_shared<const ExecuteRequest>(decode_execute_request(std::move(parts), options.limits));
      return [request, &cell_inputs](Loop& loop, std::shared_ptr<const CancelToken> cancel) {
        return run_execute(*request, cell_inputs, loop, std::move(cancel));
      };
    });
  });
}

void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);   // bytes, glibc's largest
  mallopt(M_TRIM_THRESHOLD, 256 << 20);  // bytes
}

Service::Service(ServeOptions options, LoopInputs cell, std::ostream& access_log) {
  validate(options);
  keep_freed_memory();
  // What lies on the platform now is what a request's images show.
  cell.scene.objects.clear();
  impl_ = std::make_unique<Impl>(std::move(options), std::move(cell), access_log);
  if (impl_->options.token_file) impl_->token = read_token(*impl_->options.token_file);
  httplib::Server& s = impl_->server;
  const ServeOptions& o = impl_->options;
  // Connection threads: one per admitted request, and a few to answer
  // health checks and refuse the rest with 429 meanwhile.
  const int threads = o.workers + o.queue + 4;
  s.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
  s.set_payload_max_length(static_cast<std::size_t>(o.max_body_bytes));
  s.set_read_timeout(o.read_timeout_s, 0);
  // An answer's headers and body go out in separate writes: without this,
  // Nagle's algorithm holds the body for the client's delayed ACK (~40 ms).
  s.set_tcp_nodelay(true);
  // A receive buffer that holds a whole stereo pair (4 MB; the kernel caps it
  // at net.core.rmem_max): the client hands the body over at once instead
  // of in turns with httplib's 4 KB reads, which halves the exchange on
  // loopback (docs/serve.md, "Overhead"). Accepted sockets inherit it.
  s.set_socket_options([](socket_t sock) {
    httplib::default_socket_options(sock);
    const int bytes = 4 << 20;
    setsockopt(sock, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof(bytes));
  });
  impl_->routes();
}

Service::~Service() = default;

int Service::bind() {
  const ServeOptions& o = impl_->options;
  const int port = o.port == 0 ? impl_->server.bind_to_any_port(o.host)
                               : (impl_->server.bind_to_port(o.host, o.port) ? o.port : -1);
  if (port < 0)
    throw InputError("", 0, "--listen", "cannot listen on " + o.host + ":" + std::to_string(o.port) +
                                            " (in use, or not an address of this machine)");
  return port;
}

void Service::serve() {
  {
    const std::lock_guard<std::mutex> lock(impl_->serve_mutex);
    if (impl_->stopping) return;
    impl_->serving = true;
  }
  impl_->server.listen_after_bind();
  impl_->returned = true;
}

void Service::stop() {
  {
    const std::lock_guard<std::mutex> lock(impl_->serve_mutex);
    impl_->stopping = true;
    if (!impl_->serving) return;  // serve() will not start
  }
  // httplib's stop() does nothing before its listen loop runs: wait for it.
  while (!impl_->server.is_running() && !impl_->returned) std::this_thread::yield();
  impl_->server.stop();
}

}  // namespace graspcell
