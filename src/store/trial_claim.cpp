#include "store/trial_claim.hpp"
#include "core/layers.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <random>
#include <set>
#include <sstream>

#include "io/host_name.hpp"

namespace needlesteer::store {
namespace {

// Start time of process `pid` in clock ticks since boot (field 22 of /proc/<pid>/stat), or "-".
std::string process_start(long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  if (!in || !std::getline(in, stat)) return "-";
  const std::size_t paren = stat.rfind(')');  // the command name may hold spaces and ')'
  if (paren == std::string::npos) return "-";
  std::istringstream fields(stat.substr(paren + 1));
  std::string f;
  for (int i = 3; i <= 22; ++i)
    if (!(fields >> f)) return "-";
  return f;
}

// Nonces of the runs live in this process.
std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}
std::set<std::string>& live_nonces() {
  static std::set<std::string> s;
  return s;
}

bool process_alive(const ClaimOwner& o) {
  if (o.pid <= 0) return false;
  if (kill(static_cast<pid_t>(o.pid), 0) != 0 && errno == ESRCH) return false;
  // Alive (or not ours to signal: EPERM). A reused pid has another start time.
  if (o.start == "-") return true;
  const std::string now = process_start(o.pid);
  return now == "-" || now == o.start;
}

}  // namespace

std::string ClaimOwner::to_string() const { return host + ":" + std::to_string(pid) + ":" + start + ":" + nonce; }

std::optional<ClaimOwner> ClaimOwner::parse(const std::string& text) {
  // From the right: the host name is the part that could (in theory) hold a ':'.
  const std::size_t c3 = text.rfind(':');
  if (c3 == std::string::npos || c3 == 0) return std::nullopt;
  const std::size_t c2 = text.rfind(':', c3 - 1);
  if (c2 == std::string::npos || c2 == 0) return std::nullopt;
  const std::size_t c1 = text.rfind(':', c2 - 1);
  if (c1 == std::string::npos || c1 == 0) return std::nullopt;
  ClaimOwner o;
  o.host = text.substr(0, c1);
  const std::string pid = text.substr(c1 + 1, c2 - c1 - 1);
  o.start = text.substr(c2 + 1, c3 - c2 - 1);
  o.nonce = text.substr(c3 + 1);
  if (pid.empty() || pid.size() > 18 || pid.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  if (o.start.empty() || o.nonce.empty()) return std::nullopt;
  o.pid = std::stol(pid);
  return o;
}

ClaimRun::ClaimRun() {
  owner_.host = host_name();
  owner_.pid = static_cast<long>(getpid());
  owner_.start = process_start(owner_.pid);
  std::random_device rd;
  const std::uint64_t r = (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^
                          static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  char hex[20];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(r));
  owner_.nonce = hex;
  text_ = owner_.to_string();
  std::lock_guard lock(registry_mutex());
  live_nonces().insert(owner_.nonce);
}

ClaimRun::~ClaimRun() {
  std::lock_guard lock(registry_mutex());
  live_nonces().erase(owner_.nonce);
}

double unix_now() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

bool claim_is_live(const std::optional<std::string>& owner, double heartbeat, double now, const ClaimTiming& timing) {
  if (!owner || owner->empty()) return false;                    // before schema 4: nobody to wait for
  if (!(now - heartbeat <= timing.stale_after_s)) return false;  // stale (or no heartbeat: NaN)
  const std::optional<ClaimOwner> o = ClaimOwner::parse(*owner);
  if (!o || o->host != host_name()) return true;  // elsewhere: only the heartbeat tells
  if (o->pid == static_cast<long>(getpid())) {
    std::lock_guard lock(registry_mutex());
    return live_nonces().count(o->nonce) > 0;
  }
  return process_alive(*o);
}

}  // namespace needlesteer::store
