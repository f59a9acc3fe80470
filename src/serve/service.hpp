#pragma once
/// `graspcell serve`: the loop (loop/loop.hpp) as an HTTP/1.1 + JSON service
/// for a workcell (docs/serve.md, docs/openapi.yaml). A bounded number of
/// requests is admitted at once (429 beyond it), each is answered within its
/// deadline (504 past it), bad input is a 400 carrying the command line's
/// FILE:LINE: KEY: message text, and every request is logged as one JSON line.
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include "loop/loop.hpp"
#include "serve/request.hpp"

namespace graspcell {

/// How the service listens and what it admits (`graspcell serve` options).
struct ServeOptions {
  std::string host = "127.0.0.1";   ///< address to bind (IPv4 or IPv6); not loopback only with token_file
  int port = 8470;                  ///< TCP port, [0, 65535]; 0: the OS chooses one (Service::bind returns it)
  int workers = 1;                  ///< threads that run plans, each with its own Loop, >= 1
  int queue = 4;                    ///< requests admitted beyond the busy workers, >= 0; more get 429
  long max_body_bytes = 64L << 20;  ///< bytes, largest request body, >= 1; larger gets 413
  RequestLimits limits;             ///< image pixels (413 above) and top_k
  double deadline_s = 120.0;        ///< s, from admission to the answer, > 0; later gets 504
  int retry_after_s = 1;            ///< s, the Retry-After header of a 429, >= 0
  int read_timeout_s = 10;          ///< s, a client that sends nothing for this long is dropped, >= 1
  std::optional<std::filesystem::path> token_file;  ///< the bearer token every request must carry (first line)
};

/// Splits "HOST:PORT" (IPv6 as "[::1]:PORT") into options.host and
/// options.port. Throws InputError("", 0, "--listen", ...).
void set_listen(ServeOptions& options, const std::string& listen);

/// True for the loopback addresses: 127.0.0.0/8, ::1 and "localhost".
bool is_loopback(const std::string& host);

/// Checks every field's range, and that a host other than loopback has a
/// token file. Throws InputError naming the option.
void validate(const ServeOptions& options);

/// Makes the process's allocator (glibc malloc) keep the memory a request
/// frees for the next one: blocks up to 32 MB come from the heap (mmap
/// threshold) and the heap is not trimmed below 256 MB of free space. By
/// default glibc returns the images and buffers of each plan to the system
/// and faults them back in on the next, which costs about a third of a
/// plan's CPU on the development VM (docs/serve.md, "Overhead"). The price:
/// the process keeps its peak memory. Process-wide; the Service calls it.
void keep_freed_memory();

/// The service: an HTTP server over `cell`, the workcell's inputs. Its
/// scene gives the platform, obstacles, sensor and model settings (its
/// objects are not used: a plan request's images show what lies on the
/// platform now); its grippers, weights and plan parameters are the
/// defaults a request may narrow or replace.
class Service {
 public:
  /// Validates `options` and reads the token file (InputError). Access-log
  /// lines go to `access_log` (one JSON object per line, flushed). Calls
  /// keep_freed_memory().
  Service(ServeOptions options, LoopInputs cell, std::ostream& access_log);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  /// Binds options.host:options.port and returns the port bound (the OS's
  /// choice for port 0). Throws InputError("", 0, "--listen", ...) if it cannot.
  int bind();

  /// Answers requests until stop(); then answers those already received
  /// and returns. Call after bind(), once.
  void serve();

  /// Stops serve() (callable from any thread, before or during serve()).
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspcell
