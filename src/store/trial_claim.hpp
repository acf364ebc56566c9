#pragma once
#include "core/layers.hpp"
// Trial claims: how several `needlesteer study` processes share one results database on one
// machine (docs/cli.md#several-workers).
//
// A process claims a trial before running it, in one transaction: the trial row becomes
// `running` with `owner` = this run's ClaimOwner and `heartbeat` = now (unix time, s). The
// writer thread refreshes the heartbeat of every claim it holds every ClaimTiming::heartbeat_s
// while the run lasts; storing the trial's result (or `interrupted`) releases the claim (owner
// and heartbeat NULL). Another process skips a trial whose claim is live and takes over one
// whose claim is not (claim_is_live):
//  - a heartbeat older than ClaimTiming::stale_after_s: the owner crashed, hangs or lost the
//    disk, wherever it runs;
//  - an owner on this host whose process is gone (pid not alive, or alive with another start
//    time: the pid was reused), or, in this very process, a run that has ended: taken over at
//    once, without waiting for the heartbeat to age;
//  - a `running` row without an owner (left by a program before results schema 4).
// A claim holds nothing for the result: the stored result depends only on (study, variant, trial
// index), and a result is never stored over another result (store/trial_recorder.hpp), so a
// taken-over worker that comes back just loses its duplicate.
// Host names identify machines: two containers sharing a database file must have distinct host
// names (else a live worker in the other pid namespace may look dead and be taken over, which
// costs duplicate work, never a wrong result).
#include <cstdint>
#include <optional>
#include <string>

namespace needlesteer::store {

/// Heartbeat period and the age at which a claim is taken over (seconds).
struct ClaimTiming {
  double heartbeat_s = 5.0;
  double stale_after_s = 60.0;
};

/// "host:pid:start:nonce": the host name, the process id, the process's start time (clock ticks
/// since boot, /proc/<pid>/stat; "-" where unknown) and a random 64-bit nonce (hex) per run.
struct ClaimOwner {
  std::string host;
  long pid = 0;
  std::string start;
  std::string nonce;

  std::string to_string() const;
  /// nullopt for text that is not of this form.
  static std::optional<ClaimOwner> parse(const std::string& text);
};

/// A new owner for a run of this process (a fresh nonce), registered as live in this process
/// until the object is destroyed (so a later run in the same process can take over what an
/// earlier one left, and a concurrent one cannot).
class ClaimRun {
 public:
  ClaimRun();
  ~ClaimRun();
  ClaimRun(const ClaimRun&) = delete;
  ClaimRun& operator=(const ClaimRun&) = delete;
  const ClaimOwner& owner() const { return owner_; }
  const std::string& owner_text() const { return text_; }

 private:
  ClaimOwner owner_;
  std::string text_;
};

/// Seconds since the Unix epoch (the `heartbeat` column's clock).
double unix_now();

/// Whether a `running` trial's claim (owner text, or nullopt; heartbeat in unix seconds, NaN for
/// NULL) is held by a live worker at time `now`: see the rules at the top of this file.
bool claim_is_live(const std::optional<std::string>& owner, double heartbeat, double now, const ClaimTiming& timing);

}  // namespace needlesteer::store
