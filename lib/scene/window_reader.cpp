#include "scene/window_reader.hpp"

#include <algorithm>
#include <optional>
#include <set>

namespace enrich {

Window read_window(const TomlReader& in, const std::string& table) {
  const std::string field = table + ".window";
  const std::string wname = in.string(in.require(table, "window"), field);
  const auto families = Window::families();
  if (std::find(families.begin(), families.end(), wname) == families.end()) {
    std::string list;
    for (const auto& f : families) list += (list.empty() ? "" : ", ") + f;
    in.fail(field, "\"" + wname + "\"", "unknown window (" + list + ")");
  }
  std::set<std::string> keys{"support", "one_sided"};
  if (wname == "power") keys.insert("exponents");
  if (wname == "piecewise") keys.insert({"ends", "pieces"});
  if (wname == "gaussian") keys.insert({"shape", "decay", "shifted"});
  in.allow_table("window", keys);
  auto needs = [&](const std::string& key) -> const toml::node& {
    if (!in.has("window", key)) in.fail("window." + key, "(missing)", "the " + wname + " window needs window." + key);
    return *in.find("window", key);
  };
  std::optional<Window> w;
  if (wname == "power") {
    const auto& node = needs("exponents");
    const auto ab = in.numbers(node, "window.exponents", 2);
    if (ab.size() != 2 || denominator(ab[0]) != 1 || denominator(ab[1]) != 1 || ab[0] < 1 || ab[1] < 1 ||
        ab[0] * ab[1] > Window::max_degree)
      in.fail("window.exponents", in.literal(node),
              "must be [a, b], integers ≥ 1 with a·b ≤ " + std::to_string(Window::max_degree) + ", for (1 − r^a)^b");
    w = Window::power(numerator(ab[0]).convert_to<int>(), numerator(ab[1]).convert_to<int>());
  } else if (wname == "piecewise") {
    const auto& ends_node = needs("ends");
    const auto ends = in.numbers(ends_node, "window.ends", Window::max_degree);
    const auto& pieces_node = needs("pieces");
    const toml::array* rows = pieces_node.as_array();
    if (!rows) in.fail("window.pieces", in.literal(pieces_node), "must be a list of coefficient lists, one per piece");
    std::vector<std::vector<Rational>> pieces;
    for (std::size_t p = 0; p < rows->size(); ++p)
      pieces.push_back(in.numbers(*rows->get(p), "window.pieces[" + std::to_string(p) + "]", Window::max_degree + 1));
    try {
      w = Window::piecewise(ends, pieces);
    } catch (const std::invalid_argument& e) {
      in.fail("window.pieces", in.literal(pieces_node), e.what());
    }
  } else if (wname == "gaussian") {
    const bool shifted = in.boolean("window", "shifted").value_or(true);
    if (in.has("window", "shape") && in.has("window", "decay"))
      in.fail("window", "(shape and decay)", "give the Gaussian's shape c or its decay a = 1/c², not both");
    for (const std::string key : {"shape", "decay"})
      if (in.has("window", key) && !(*in.number("window", key) > 0))
        in.fail("window." + key, in.literal(*in.find("window", key)), "must be > 0");
    w = in.has("window", "decay") ? Window::gaussian_decay(*in.number("window", "decay"), shifted)
                                  : Window::gaussian_shape(in.number("window", "shape").value_or(Rational(2, 5)), shifted);
  } else {
    w = Window::parse(wname);
  }
  if (const auto support = in.string("window", "support")) {
    if (*support != "closed" && *support != "open")
      in.fail("window.support", "\"" + *support + "\"", "must be \"closed\" (|z| ≤ 1) or \"open\" (|z| < 1)");
    w->set_open(*support == "open");
  }
  w->set_one_sided(in.boolean("window", "one_sided").value_or(false));
  return *w;
}

}  // namespace enrich
