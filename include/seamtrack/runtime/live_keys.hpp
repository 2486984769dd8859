// The settings an operator may change while seamd runs, by the names `seamctl
// get/set` use ("control.kp", "control.limits.max_step_mm", ...): their values,
// and a copy with one of them set from text through the config file's parser.
// The status socket's get/set, the weld recording and its replay share them.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "seamtrack/runtime/frame_step.hpp"

namespace seamtrack::runtime {

std::span<const std::string_view> live_keys() noexcept;
bool is_live_key(std::string_view key) noexcept;

// The value as `seamctl get` prints it; throws Error for a key not in live_keys().
nlohmann::json live_value(const LiveSettings& s, std::string_view key);
// All live keys and their values, one object.
nlohmann::json live_values(const LiveSettings& s);

// s with `key` set from `value` (YAML text: 0.8, [[...]], clip), checked as on
// load; origin names the source in error messages. Throws ConfigError or Error.
LiveSettings with_live_value(const LiveSettings& s, const std::string& key, const std::string& value,
                             const std::string& origin);

}  // namespace seamtrack::runtime
