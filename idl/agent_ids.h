#pragma once
/// Which agents one process hosts, as the command line and a participant's identity write them:
/// ids and inclusive ranges, comma-separated ("0-9,20,30-39"). Pure: no DDS here.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace otaform::idl {

/// The largest agent id: ids travel as uint16 and n <= 65535.
inline constexpr int kMaxAgentId = 65534;

/// One entry, "3" -> [3, 3] or "0-2" -> [0, 2]; nullopt when it is neither an id nor a range.
/// Throws std::invalid_argument, with `what` ("--ids = '0-99999'") before the reason, for an id
/// above kMaxAgentId or a range FIRST-LAST with FIRST > LAST.
std::optional<std::pair<int, int>> parse_id_range(std::string_view entry, const std::string& what);

/// "0-9,20,30-39" -> the ids, ascending. Throws std::invalid_argument naming `option`, the text
/// and what was expected: "--ids = '3-1', expected FIRST-LAST with FIRST <= LAST"; an empty list
/// or entry, an entry that is not an id or range, an id given twice.
std::vector<int> parse_agent_ids(std::string_view text, std::string_view option);

/// Ascending unique ids -> the shortest text parse_agent_ids reads back: {0, 1, 2, 3, 5} ->
/// "0-3,5".
std::string agent_ids_text(const std::vector<int>& ids);

/// Ascending unique ids -> their contiguous ranges [first, last]: {0, 1, 2, 5} -> [0, 2], [5, 5].
/// An agent process reads the aggregates (and link messages) of each range with one reader.
std::vector<std::pair<int, int>> id_ranges(const std::vector<int>& ids);

/// The process name of a process hosting `ids` (ascending, at least one): "agent-3" for one
/// agent (the name of a one-agent process, which is also its agent's name), "agents-0-3,5" for
/// several.
std::string agents_process_name(const std::vector<int>& ids);

/// "agent-<i>": the name under which agent i's Status goes out, whichever process hosts it.
std::string agent_name(int id);

}  // namespace otaform::idl
