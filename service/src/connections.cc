#include "connections.h"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "cyclo/api/reader.h"
#include "cyclo/service/problem.h"

namespace cyclo::service {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

thread_local ConnectionState t_connection;
thread_local bool t_reserve_worker = false;

/// poll() one descriptor: its revents, 0 on timeout, -1 on error (EINTR retried).
int wait_fd(int fd, short events, int timeout_ms) {
  pollfd p{fd, events, 0};
  for (;;) {
    const int r = ::poll(&p, 1, timeout_ms);
    if (r < 0 && errno == EINTR) continue;
    return r > 0 ? p.revents : r;
  }
}

std::string numeric_address(const sockaddr_storage& a, socklen_t len, int* port) {
  char host[NI_MAXHOST] = "", serv[NI_MAXSERV] = "";
  if (::getnameinfo(reinterpret_cast<const sockaddr*>(&a), len, host, sizeof host, serv, sizeof serv,
                    NI_NUMERICHOST | NI_NUMERICSERV) != 0)
    return {};
  if (port) *port = std::atoi(serv);
  return host;
}

std::string peer_address(int fd, int* port = nullptr) {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  if (::getpeername(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) return {};
  return numeric_address(a, len, port);
}

std::string local_address(int fd, int* port) {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) return {};
  return numeric_address(a, len, port);
}

int to_ms(Clock::duration d) {
  const auto ms = std::chrono::duration_cast<milliseconds>(d).count();
  return static_cast<int>(std::clamp<long long>(ms, 1, 1 << 30));
}

// A socket stream whose reads give up at the request's deadlines: the head's (request line and headers,
// until the blank line) and the whole request's. A read that gives up marks the connection timed out.
class DeadlineStream final : public httplib::Stream {
 public:
  DeadlineStream(int fd, milliseconds idle_read, milliseconds idle_write)
      : fd_(fd), idle_read_(idle_read), idle_write_(idle_write) {}

  void begin_request(milliseconds head, milliseconds whole) {
    const auto now = Clock::now();
    head_deadline_ = now + head;
    whole_deadline_ = now + std::max(head, whole);
    in_head_ = true;
    tail_ = 0;
    written_ = 0;
    t_connection.timed_out = false;
    t_connection.close_after = false;
  }
  std::size_t written() const { return written_; }
  bool buffered() const { return pos_ < len_; }  ///< the next request has arrived already (pipelining)

  bool is_readable() const override { return pos_ < len_ || wait_readable(); }
  bool is_writable() const override { return wait_fd(fd_, POLLOUT, static_cast<int>(idle_write_.count())) > 0; }

  ssize_t read(char* ptr, size_t size) override {
    if (pos_ >= len_) {
      if (!wait_readable()) return -1;
      ssize_t n;
      do {
        n = ::recv(fd_, buf_, sizeof buf_, 0);
      } while (n < 0 && errno == EINTR);
      if (n <= 0) return n;
      pos_ = 0;
      len_ = static_cast<std::size_t>(n);
    }
    const std::size_t n = std::min(size, len_ - pos_);
    std::memcpy(ptr, buf_ + pos_, n);
    if (in_head_) scan(buf_ + pos_, n);
    pos_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (!is_writable()) return -1;
    ssize_t n;
    do {
      n = ::send(fd_, ptr, size, MSG_NOSIGNAL);
    } while (n < 0 && errno == EINTR);
    if (n > 0) written_ += static_cast<std::size_t>(n);
    return n;
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override { ip = peer_address(fd_, &port); }
  void get_local_ip_and_port(std::string& ip, int& port) const override { ip = local_address(fd_, &port); }
  socket_t socket() const override { return fd_; }

 private:
  bool wait_readable() const {
    const auto deadline = in_head_ ? std::min(head_deadline_, whole_deadline_) : whole_deadline_;
    const auto left = deadline - Clock::now();
    if (left <= Clock::duration::zero()) {
      t_connection.timed_out = true;
      return false;
    }
    const int r = wait_fd(fd_, POLLIN, std::min(to_ms(left), static_cast<int>(idle_read_.count())));
    if (r == 0) t_connection.timed_out = true;
    return r > 0;
  }
  // The head ends at the first empty line ("\r\n\r\n", or "\n\n" from lenient clients).
  void scan(const char* p, std::size_t n) {
    for (std::size_t i = 0; i < n && in_head_; ++i) {
      tail_ = (tail_ << 8) | static_cast<unsigned char>(p[i]);
      if ((tail_ & 0xFFFFFFFFu) == 0x0D0A0D0Au || (tail_ & 0xFFFFu) == 0x0A0Au) in_head_ = false;
    }
  }

  int fd_;
  milliseconds idle_read_, idle_write_;
  Clock::time_point head_deadline_{}, whole_deadline_{};
  bool in_head_ = true;
  std::uint32_t tail_ = 0;
  std::size_t written_ = 0;
  char buf_[4096];
  std::size_t pos_ = 0, len_ = 0;
};

// Half-closes, lets the client read what was written (closing with unread input would reset the
// connection and could destroy the answer in flight), then closes.
void close_gracefully(int fd) {
  ::shutdown(fd, SHUT_WR);
  const auto end = Clock::now() + milliseconds(200);
  char scratch[4096];
  while (Clock::now() < end) {
    if (wait_fd(fd, POLLIN, 50) <= 0) continue;
    const ssize_t n = ::recv(fd, scratch, sizeof scratch, MSG_DONTWAIT);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) break;
  }
  ::close(fd);
}

}  // namespace

const ConnectionState& current_connection() { return t_connection; }

void close_after_response() { t_connection.close_after = true; }

bool peer_closed(int fd) {
  if (fd < 0) return false;
  const int r = wait_fd(fd, POLLIN | POLLRDHUP, 0);
  if (r <= 0) return false;
  if (r & (POLLERR | POLLHUP | POLLRDHUP | POLLNVAL)) return true;
  if (r & POLLIN) {
    char c;
    const ssize_t n = ::recv(fd, &c, 1, MSG_PEEK | MSG_DONTWAIT);
    return n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR);
  }
  return false;
}

// ---- idle connections ----

bool IdleConnections::shed_one() {
  std::lock_guard lock(mu_);
  if (idle_ <= shed_) return false;
  ++shed_;
  return true;
}

bool IdleConnections::should_close() {
  std::lock_guard lock(mu_);
  if (shed_ <= 0) return false;
  --shed_;
  return true;
}

// ---- the pool ----

ConnectionPool::ConnectionPool(std::size_t workers, std::size_t reserve, IdleConnections* idle)
    : workers_(std::max<std::size_t>(workers, 1)), idle_(idle) {
  for (std::size_t i = 0; i < workers_; ++i) threads_.emplace_back([this] { run(false); });
  for (std::size_t i = 0; i < reserve; ++i) threads_.emplace_back([this] { run(true); });
}

ConnectionPool::~ConnectionPool() { shutdown(); }

void ConnectionPool::enqueue(std::function<void()> fn) {
  {
    std::lock_guard lock(mu_);
    const bool worker_idle = busy_ + main_jobs_.size() < workers_;
    // No worker free: one serving an idle keep-alive connection closes it and takes this one; failing
    // that, a reserved worker takes it.
    if (!worker_idle && !(idle_ && idle_->shed_one()) && reserve_idle_ > reserve_jobs_.size()) {
      reserve_jobs_.push_back(std::move(fn));
      reserve_cv_.notify_one();
      return;
    }
    main_jobs_.push_back(std::move(fn));
  }
  main_cv_.notify_one();
}

void ConnectionPool::run(bool reserve) {
  t_reserve_worker = reserve;
  auto& jobs = reserve ? reserve_jobs_ : main_jobs_;
  auto& cv = reserve ? reserve_cv_ : main_cv_;
  for (;;) {
    std::function<void()> fn;
    {
      std::unique_lock lock(mu_);
      if (reserve) ++reserve_idle_;
      cv.wait(lock, [&] { return stopping_ || !jobs.empty(); });
      if (reserve) --reserve_idle_;
      if (jobs.empty()) return;  // stopping, nothing left
      fn = std::move(jobs.front());
      jobs.pop_front();
      if (!reserve) ++busy_;
    }
    try {
      fn();
    } catch (...) {
      // process_and_close_socket catches everything itself; nothing may end a worker.
    }
    if (!reserve) {
      std::lock_guard lock(mu_);
      --busy_;
    }
  }
}

void ConnectionPool::shutdown() {
  {
    std::lock_guard lock(mu_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
  }
  main_cv_.notify_all();
  reserve_cv_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

// ---- the server ----

bool GuardedServer::admit(const std::string& address) {
  std::lock_guard lock(mu_);
  int& n = per_address_[address];
  if (n >= limits_.max_per_address) return false;
  ++n;
  return true;
}

void GuardedServer::release(const std::string& address) {
  std::lock_guard lock(mu_);
  auto it = per_address_.find(address);
  if (it != per_address_.end() && --it->second <= 0) per_address_.erase(it);
}

void GuardedServer::refuse(int fd, const std::string& remote, int status, const std::string& code,
                           const std::string& detail, bool retry_after) {
  const std::string body = api::json_text(make_problem(status, code, detail).body);
  std::string head = "HTTP/1.1 " + std::to_string(status) + " " + status_title(status) +
                     "\r\nContent-Type: application/problem+json\r\nContent-Length: " + std::to_string(body.size()) +
                     "\r\nConnection: close\r\n";
  if (retry_after) head += "Retry-After: 1\r\n";
  const std::string text = head + "\r\n" + body;
  std::size_t sent = 0;
  while (sent < text.size() && wait_fd(fd, POLLOUT, 1000) > 0) {
    const ssize_t n = ::send(fd, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  try {
    if (on_refused) on_refused(remote, status, code);
  } catch (...) {
  }
}

bool GuardedServer::process_and_close_socket(socket_t sock) {
  t_connection = {sock, t_reserve_worker, false, false};
  const bool reserve = t_reserve_worker;
  const std::string remote = peer_address(sock);
  bool ret = false;
  if (!admit(remote)) {
    refuse(sock, remote, 503, "too_many_connections",
           "this address has " + std::to_string(limits_.max_per_address) +
               " connections open already (--max-connections-per-address); close one or retry later",
           true);
  } else {
    const milliseconds head = reserve ? std::min(limits_.header_timeout, limits_.reserve_header_timeout) : limits_.header_timeout;
    const milliseconds whole = reserve ? head : limits_.read_timeout;
    DeadlineStream strm(sock, milliseconds(read_timeout_sec_ * 1000 + read_timeout_usec_ / 1000),
                        milliseconds(write_timeout_sec_ * 1000 + write_timeout_usec_ / 1000));
    // Each request waits for its first byte like httplib's keep-alive loop (the reserve only briefly),
    // and gives up when the server stops.
    const auto idle = reserve ? head : milliseconds(keep_alive_timeout_sec_ * 1000);
    for (std::size_t left = reserve ? 1 : keep_alive_max_count_; left > 0; --left) {
      bool readable = strm.buffered();
      bool shed = false;
      const bool sheddable = !readable && !reserve;
      if (sheddable) idle_.enter();
      for (const auto start = Clock::now(); !readable && svr_sock_ != INVALID_SOCKET && Clock::now() - start < idle;) {
        const int r = wait_fd(sock, POLLIN, 50);
        if (r != 0) {
          readable = r > 0;
          break;
        }
        if (!reserve && idle_.should_close()) {  // a new connection needs this worker
          // A request the client sent on this connection since the last poll is served (as the connection's
          // last, with Connection: close) rather than thrown away by the close, which the client would see
          // as a reset or a hang-up. What arrives after the close's FIN is the race every HTTP/1.1 server
          // closing an idle connection has (RFC 9112 9.3.1: the client retries).
          shed = true;
          readable = wait_fd(sock, POLLIN, 0) > 0;
          break;
        }
      }
      if (sheddable) idle_.leave();
      if (!readable) break;
      strm.begin_request(head, whole);
      bool closed = false;
      try {
        ret = process_request(strm, left == 1 || shed, closed, nullptr);
      } catch (...) {
        ret = false;
      }
      if (!ret && t_connection.timed_out && strm.written() == 0) {
        refuse(sock, remote, 408, "request_timeout",
               "the request did not arrive in time: its head within " + std::to_string(head.count() / 1000) +
                   " s (--header-timeout-s), the whole request within " + std::to_string(whole.count() / 1000) +
                   " s (--read-timeout-s)",
               false);
      }
      if (!ret || closed || t_connection.close_after || shed) break;
    }
    release(remote);
  }
  close_gracefully(sock);
  t_connection = {};
  return ret;
}

}  // namespace cyclo::service
