// A request's field table (requests/field.hpp) as the options of a subcommand, and its errors
// spelled with the CLI's flags. Each field becomes the option its member type calls for: a number
// (add_number_option), a count in [min, max] (add_count_option), a text, a flag, repeatable texts,
// a range "A:B" or a pair of numbers given as two options.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "stickslip/requests/field.hpp"

namespace stickslip::cli {

/// What is read into the request once the command line and the config table are applied: the
/// texts of the range fields ("A:B", parse_range's message names the option) and the flags that
/// turn a field off.
class BoundRequest {
 public:
  void finish() const {
    for (const auto& f : finishers_) f.second();
  }
  std::vector<std::pair<std::string, std::function<void()>>> finishers_;
};

namespace detail {
inline void add_field(CLI::App& sub, const FieldInfo& f, double& v, BoundRequest&) {
  add_number_option(sub, f.flag(), v, f.meaning);
}
inline void add_field(CLI::App& sub, const FieldInfo& f, std::optional<double>& v, BoundRequest&) {
  add_number_option(sub, f.flag(), v, f.meaning);
}
template <class T>
  requires std::is_integral_v<T> && (!std::is_same_v<T, bool>)
void add_field(CLI::App& sub, const FieldInfo& f, T& v, BoundRequest&) {
  add_count_option(sub, f.flag(), v, f.meaning, f.min, f.max);
}
inline void add_field(CLI::App& sub, const FieldInfo& f, std::string& v, BoundRequest&) {
  auto* o = sub.add_option(f.flag(), v, f.meaning);
  if (!v.empty()) o->capture_default_str();
}
inline void add_field(CLI::App& sub, const FieldInfo& f, std::optional<std::string>& v, BoundRequest&) {
  sub.add_option_function<std::string>(f.flag(), [&v](const std::string& s) { v = s; }, f.meaning);
}
inline void add_field(CLI::App& sub, const FieldInfo& f, bool& v, BoundRequest& b) {
  // A field that is on by default and a flag that turns it off (boundaries, --no-boundaries).
  if (f.cli.rfind("--no-", 0) == 0 && f.name.rfind("no_", 0) != 0 && f.cli.find_first_of("{,") == std::string::npos) {
    auto off = std::make_shared<bool>(false);
    sub.add_flag(f.cli, *off, f.meaning);
    b.finishers_.emplace_back(f.name, [off, &v] {
      if (*off) v = false;
    });
    return;
  }
  sub.add_flag(f.cli.empty() ? f.flag() : f.cli, v, f.meaning);
}
inline void add_field(CLI::App& sub, const FieldInfo& f, std::vector<std::string>& v, BoundRequest&) {
  sub.add_option(f.flag(), v, f.meaning)->take_all();
}
inline void add_field(CLI::App& sub, const FieldInfo& f, std::pair<double, double>& v, BoundRequest& b) {
  if (!f.cli_second.empty()) {  // two options, e.g. --seed-x and --seed-y
    add_number_option(sub, f.flag(), v.first, f.meaning);
    add_number_option(sub, f.cli_second, v.second, f.meaning_second);
    return;
  }
  auto text = std::make_shared<std::string>(format_double(v.first) + ":" + format_double(v.second));
  sub.add_option(f.flag(), *text, f.meaning)->capture_default_str();
  b.finishers_.emplace_back(f.name, [text, &v, flag = f.flag()] { v = parse_range(*text, flag); });
}
inline void add_field(CLI::App&, const FieldInfo& f, std::vector<Eigen::VectorXd>&, BoundRequest&) {
  throw std::logic_error("field " + f.name + ": an array is not a command line option");
}
}  // namespace detail

/// Add an option per field of R (those on the CLI) to `sub`, filling `*r`. Call finish() on the
/// result in the callback, after resolve().
template <class R>
std::shared_ptr<BoundRequest> add_request_options(CLI::App& sub, const std::shared_ptr<R>& r) {
  auto bound = std::make_shared<BoundRequest>();
  const std::vector<FieldInfo> infos = field_infos<R>(Spelling::cli);  // meanings with the flags
  for (std::size_t i = 0; i < R::fields().size(); ++i) {
    const RequestField<R>& f = R::fields()[i];
    if (!f.info.on_cli()) continue;
    std::visit([&](auto member) { detail::add_field(sub, infos[i], (*r).*member, *bound); }, f.member);
  }
  return bound;
}

}  // namespace stickslip::cli
