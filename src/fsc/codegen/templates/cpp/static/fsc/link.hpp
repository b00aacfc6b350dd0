// fsc/link.hpp: the live link of FSC Designer's C++ target (part of fsc, not generated).
//
// A generated driver run with `--link PORT` publishes every step's trace line to the viewers
// connecting to that port (fsc monitor, the designer): SPEC section 9's lines, `{"hello": ...}`
// first (computed when the code was generated, with the SHA-256 of the design file), then one
// record per step with "@time", `{"dropped": N}` when a viewer's queue overflowed, and
// `{"heartbeat": {"steps": N}}` when idle. POSIX sockets only, no other dependency.
//
// The control loop's side, publish(), never waits for a viewer: it appends the line to a ring
// buffer per viewer (full, the oldest line is dropped and counted) under a mutex that the
// sender thread holds only to take lines off the rings, and wakes that thread when it sleeps
// on a ring it had emptied. The sender thread accepts viewers, sends on non-blocking sockets,
// writes heartbeats and notices viewers that left. Without viewers publish() is one atomic
// load. The driver includes this header only when built with FSC_LINK=1 (the Makefile's
// default; `make FSC_LINK=0` compiles the link out).
#ifndef FSC_LINK_HPP
#define FSC_LINK_HPP

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace fsc {

class LinkPublisher {
 public:
  using Line = std::shared_ptr<const std::string>;

  // Listens on host:port (port 0: any free port, see port()); `hello` is the object of each
  // viewer's first line (JSON). Throws std::runtime_error when it cannot listen.
  LinkPublisher(int port, const std::string& hello, const char* host = "127.0.0.1",
                std::size_t queue_size = 1024, double heartbeat = 1.0)
      : hello_("{\"hello\": " + hello + "}\n"),
        queue_size_(queue_size == 0 ? 1 : queue_size),
        heartbeat_(heartbeat) {
    listener_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (listener_ < 0) fail("socket", host, port);
    const int on = 1;
    ::setsockopt(listener_, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    if (::inet_pton(AF_INET, host, &address.sin_addr) != 1) {
      ::close(listener_);
      throw std::runtime_error(std::string("cannot listen on ") + host + ": not an IPv4 address");
    }
    if (::bind(listener_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
        ::listen(listener_, 16) != 0) {
      const int error = errno;
      ::close(listener_);
      errno = error;
      fail("bind", host, port);
    }
    socklen_t length = sizeof address;
    ::getsockname(listener_, reinterpret_cast<sockaddr*>(&address), &length);
    port_ = ntohs(address.sin_port);
    nonblocking(listener_);
    if (::pipe(wake_) != 0) fail("pipe", host, port);
    nonblocking(wake_[0]);
    nonblocking(wake_[1]);
    thread_ = std::thread([this] { run(); });
  }

  LinkPublisher(const LinkPublisher&) = delete;
  LinkPublisher& operator=(const LinkPublisher&) = delete;
  ~LinkPublisher() { close(); }

  int port() const { return port_; }

  // Whether anyone watches: the step builds a line for the link only then.
  bool watched() const { return watching_.load(std::memory_order_relaxed) > 0; }

  // Counts a step; queues its line (no newline) for every viewer connected now. Never waits
  // for a viewer: a full ring drops its oldest line.
  void publish(std::string line) {
    published_.fetch_add(1, std::memory_order_relaxed);
    if (!watched()) return;
    line += '\n';
    const Line item = std::make_shared<const std::string>(std::move(line));
    bool wake = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& viewer : viewers_) {
        wake = viewer->push(item, queue_size_) || wake;
      }
      wake = wake && sleeping_;
      if (wake) sleeping_ = false;
    }
    if (wake) {
      const char byte = 0;
      [[maybe_unused]] const auto ignored = ::write(wake_[1], &byte, 1);
    }
  }

  // Counts a step no one watches (the driver builds no line for it).
  void skip() { published_.fetch_add(1, std::memory_order_relaxed); }

  // Waits until `count` viewers are connected.
  void wait_for_viewers(int count) {
    std::unique_lock<std::mutex> lock(mutex_);
    connected_.wait(lock, [&] { return static_cast<int>(viewers_.size()) >= count; });
  }

  // Sends what is queued (for up to `timeout` seconds), then closes every connection.
  void close(double timeout = 2.0) {
    if (closed_) return;
    closed_ = true;
    deadline_ = std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(timeout));
    closing_.store(true);
    const char byte = 0;
    [[maybe_unused]] const auto ignored = ::write(wake_[1], &byte, 1);
    if (thread_.joinable()) thread_.join();
    ::close(wake_[0]);
    ::close(wake_[1]);
  }

 private:
  static constexpr std::size_t chunk = 1 << 16;  // bytes taken ahead for a viewer's socket
  static constexpr int send_buffer = 1 << 16;     // the kernel's, per viewer

  struct Viewer {
    int fd;
    std::vector<Line> ring;  // the lines waiting, oldest at `head`
    std::size_t head = 0;
    std::size_t count = 0;
    std::uint64_t dropped = 0;  // lines let go since the last one taken
    std::string out;            // bytes taken off the ring, not sent yet (sender only)
    std::chrono::steady_clock::time_point last_sent = std::chrono::steady_clock::now();

    // Under the mutex: true when the ring was empty (the sender may sleep on it).
    bool push(const Line& item, std::size_t capacity) {
      if (ring.size() < capacity) ring.resize(capacity);
      if (count == capacity) {  // full: the oldest goes
        ring[head] = nullptr;
        head = (head + 1) % capacity;
        --count;
        ++dropped;
      }
      ring[(head + count) % capacity] = item;
      return ++count == 1;
    }
  };

  std::string hello_;
  std::size_t queue_size_;
  double heartbeat_;
  int listener_ = -1;
  int port_ = 0;
  int wake_[2] = {-1, -1};
  std::mutex mutex_;  // viewers_ and their rings
  std::condition_variable connected_;
  std::vector<std::unique_ptr<Viewer>> viewers_;
  std::atomic<int> watching_{0};
  std::atomic<std::uint64_t> published_{0};
  bool sleeping_ = false;  // under the mutex
  std::atomic<bool> closing_{false};
  bool closed_ = false;
  std::chrono::steady_clock::time_point deadline_;
  std::thread thread_;

  [[noreturn]] static void fail(const char* what, const char* host, int port) {
    throw std::runtime_error(std::string("cannot listen on ") + host + ":" +
                             std::to_string(port) + ": " + what + ": " + std::strerror(errno));
  }

  static void nonblocking(int fd) { ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK); }

  // ---- the sender thread ----------------------------------------------------------------

  void run() {
    std::vector<pollfd> fds;
    std::vector<Viewer*> watched_now;
    for (;;) {
      for (auto& viewer : viewers_) {  // only this thread changes the list: no lock to read it
        fill(*viewer);
        send(*viewer);
      }
      forget_gone();
      bool pending = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (auto& viewer : viewers_) {
          pending = pending || !viewer->out.empty() || viewer->count > 0;
        }
      }
      if (closing_.load() && (!pending || std::chrono::steady_clock::now() >= deadline_)) break;
      int timeout_ms = 50;
      if (!closing_.load()) {
        std::lock_guard<std::mutex> lock(mutex_);
        sleeping_ = true;
        for (auto& viewer : viewers_) {
          if (viewer->count > 0 && viewer->out.size() < chunk) sleeping_ = false;
        }
        timeout_ms = sleeping_ ? static_cast<int>(heartbeat_ * 1000) : 0;
      }
      fds.clear();
      watched_now.clear();
      fds.push_back({listener_, POLLIN, 0});
      fds.push_back({wake_[0], POLLIN, 0});
      for (auto& viewer : viewers_) {
        fds.push_back({viewer->fd,
                       static_cast<short>(POLLIN | (viewer->out.empty() ? 0 : POLLOUT)), 0});
        watched_now.push_back(viewer.get());
      }
      const int ready = ::poll(fds.data(), fds.size(), timeout_ms);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        sleeping_ = false;
      }
      if (ready > 0) {
        if (fds[1].revents & POLLIN) {
          char buffer[256];
          while (::read(wake_[0], buffer, sizeof buffer) > 0) {
          }
        }
        for (std::size_t k = 0; k < watched_now.size(); ++k) {
          Viewer& viewer = *watched_now[k];
          const short events = fds[k + 2].revents;
          if (events & (POLLIN | POLLHUP | POLLERR)) {
            if (!still_there(viewer)) {
              drop(viewer);
              continue;
            }
          }
          if (events & POLLOUT) send(viewer);
        }
        forget_gone();
        if (fds[0].revents & POLLIN) accept_all();
      }
      beat();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& viewer : viewers_) {
      if (viewer->fd >= 0) ::close(viewer->fd);
    }
    viewers_.clear();
    watching_.store(0);
    ::close(listener_);
  }

  void accept_all() {
    for (;;) {
      const int fd = ::accept(listener_, nullptr, nullptr);
      if (fd < 0) return;  // EAGAIN: no one else waiting
      nonblocking(fd);
      const int on = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
      // a stalled viewer holds this much in the kernel, not megabytes: beyond it, its ring
      // drops the oldest lines (and says so)
      ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &send_buffer, sizeof send_buffer);
      auto viewer = std::make_unique<Viewer>();
      viewer->fd = fd;
      viewer->out = hello_;
      Viewer* added = viewer.get();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        viewers_.push_back(std::move(viewer));
        watching_.store(static_cast<int>(viewers_.size()));
      }
      connected_.notify_all();
      send(*added);
    }
  }

  // Takes lines off the viewer's ring into its output, a chunk ahead at most; a gap (lines
  // the ring let go) is said first.
  void fill(Viewer& viewer) {
    if (viewer.fd < 0 || viewer.out.size() >= chunk) return;
    std::vector<Line> taken;
    std::uint64_t dropped = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      std::size_t bytes = viewer.out.size();
      const std::size_t capacity = viewer.ring.size();
      if (viewer.count > 0) {  // the lines let go came right before the oldest kept
        dropped = viewer.dropped;
        viewer.dropped = 0;
      }
      while (viewer.count > 0 && bytes < chunk) {
        Line& slot = viewer.ring[viewer.head];
        bytes += slot->size();
        taken.push_back(std::move(slot));
        viewer.head = (viewer.head + 1) % capacity;
        --viewer.count;
      }
    }
    if (dropped > 0) viewer.out += "{\"dropped\": " + std::to_string(dropped) + "}\n";
    for (const Line& line : taken) viewer.out += *line;
  }

  void send(Viewer& viewer) {
    while (viewer.fd >= 0 && !viewer.out.empty()) {
      const ssize_t sent = ::send(viewer.fd, viewer.out.data(), viewer.out.size(),
                                  MSG_NOSIGNAL | MSG_DONTWAIT);
      if (sent < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
        drop(viewer);
        return;
      }
      viewer.out.erase(0, static_cast<std::size_t>(sent));
      viewer.last_sent = std::chrono::steady_clock::now();
      if (viewer.out.size() < chunk / 2) fill(viewer);
    }
  }

  // A viewer sends nothing: readable means it closed (or sent junk, ignored).
  static bool still_there(Viewer& viewer) {
    char buffer[4096];
    const ssize_t got = ::recv(viewer.fd, buffer, sizeof buffer, MSG_DONTWAIT);
    if (got > 0) return true;
    return got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR);
  }

  // Marks a viewer gone (closed now, removed by forget_gone at a safe point).
  static void drop(Viewer& viewer) {
    if (viewer.fd >= 0) ::close(viewer.fd);
    viewer.fd = -1;
  }

  void forget_gone() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t kept = 0;
    for (auto& viewer : viewers_) {
      if (viewer->fd >= 0) viewers_[kept++] = std::move(viewer);
    }
    viewers_.resize(kept);
    watching_.store(static_cast<int>(kept));
  }

  void beat() {
    const auto now = std::chrono::steady_clock::now();
    const auto idle = std::chrono::duration<double>(heartbeat_);
    for (auto& viewer : viewers_) {
      bool empty;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        empty = viewer->count == 0;
      }
      if (viewer->fd >= 0 && empty && viewer->out.empty() && now - viewer->last_sent >= idle) {
        viewer->out = "{\"heartbeat\": {\"steps\": " +
                      std::to_string(published_.load(std::memory_order_relaxed)) + "}}\n";
        viewer->last_sent = now;
        send(*viewer);
      }
    }
  }
};

}  // namespace fsc

#endif  // FSC_LINK_HPP
