#pragma once
// Who may command the vehicle through the bridge, and which commands are current
// (docs/dds.md, "Command authority"): a command is obeyed only from a source on the
// pipeline file's allow-list, only if its sequence number is newer than the last one
// accepted from that source (and not beyond the present in ns, so that one absurd number
// cannot lock a source out), and only if it was sent at most max_age seconds ago. A STOP
// from an allowed source is obeyed even when it is stale or out of order: refusing to stop
// is never the safe side.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace onestack::plugins::dds_bridge {

class CommandAuthority {
 public:
  // `allowed`: source names (empty: every command is refused). `max_age_s` > 0.
  CommandAuthority(std::vector<std::string> allowed, double max_age_s);
  // "" if a command from `source` numbered `sequence`, sent `age_s` seconds ago (nullopt:
  // the sample carries no send time, which is refused), is accepted; a newer sequence then
  // becomes that source's latest. Otherwise why it is refused; nothing is remembered then.
  // `now_ns`: this host's wall clock in ns since the epoch (the bound on sequence numbers).
  std::string admit(const std::string& source, std::uint64_t sequence, std::optional<double> age_s, bool is_stop,
                    std::uint64_t now_ns);

 private:
  std::vector<std::string> allowed_;
  std::vector<std::uint64_t> last_;  // per allowed source: the last accepted sequence (0: none yet)
  double max_age_;
};

}  // namespace onestack::plugins::dds_bridge
