#include "spline_json.hpp"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "bspline/error.hpp"

namespace bspline::cli {
namespace {

using nlohmann::json;

Error json_error(const std::string& path, const std::string& what) {
  return Error(ErrorKind::data, path + ": " + what);
}

const json& member(const json& object, const char* key, const std::string& path) {
  const auto it = object.find(key);
  if (it == object.end()) throw json_error(path, std::string("missing key \"") + key + "\"");
  return *it;
}

std::vector<double> numbers(const json& array, const std::string& name, const std::string& path) {
  if (!array.is_array()) throw json_error(path, name + " must be an array of numbers");
  std::vector<double> values;
  values.reserve(array.size());
  for (std::size_t i = 0; i < array.size(); ++i) {
    if (!array[i].is_number()) {
      throw json_error(path, name + "[" + std::to_string(i) + "] is a " + array[i].type_name() + ", not a number");
    }
    values.push_back(array[i].get<double>());
  }
  return values;
}

int small_integer(const json& value, const std::string& name, const std::string& path) {
  if (!value.is_number_integer() || value.get<long long>() < 0 || value.get<long long>() > 1000000) {
    throw json_error(path, "\"" + name + "\" must be a non-negative integer, got " + value.dump());
  }
  return static_cast<int>(value.get<long long>());
}

}  // namespace

void append_number(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 17);
  out.append(buffer, result.ptr);
}

std::string spline_to_json(const Spline& spline) {
  std::string out = "{\"degree\":" + std::to_string(spline.degree()) +
                    ",\"dimension\":" + std::to_string(spline.dimension()) + ",\"domain\":[";
  append_number(out, spline.domain_begin());
  out += ',';
  append_number(out, spline.domain_end());
  out += "],\"boundary\":" + json(to_string(spline.boundary())).dump() +
         ",\"periodic\":" + (spline.periodic() ? "true" : "false") + ",\"knots\":[";
  for (std::size_t i = 0; i < spline.knots().size(); ++i) {
    if (i > 0) out += ',';
    append_number(out, spline.knots()[i]);
  }
  out += "],\"coefficients\":[";
  const std::size_t d = spline.dimension();
  for (std::size_t i = 0; i < spline.coefficient_count(); ++i) {
    out += i > 0 ? ",[" : "[";
    for (std::size_t k = 0; k < d; ++k) {
      if (k > 0) out += ',';
      append_number(out, spline.coefficients()[i * d + k]);
    }
    out += ']';
  }
  out += "]}\n";
  return out;
}

Spline spline_from_json(const std::string& path, const std::string& text) {
  json document;
  try {
    document = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers like 1e999
    std::string what = e.what();
    const std::size_t bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    throw json_error(path, what);
  }
  if (!document.is_object()) throw json_error(path, "expected a JSON object (a spline written by bspline fit)");
  const int degree = small_integer(member(document, "degree", path), "degree", path);
  const int dimension = small_integer(member(document, "dimension", path), "dimension", path);
  const json& boundary_text = member(document, "boundary", path);
  if (!boundary_text.is_string()) throw json_error(path, "\"boundary\" must be a string");
  const json& periodic = member(document, "periodic", path);
  if (!periodic.is_boolean()) throw json_error(path, "\"periodic\" must be true or false");
  std::vector<double> knots = numbers(member(document, "knots", path), "\"knots\"", path);
  const json& rows = member(document, "coefficients", path);
  if (!rows.is_array()) throw json_error(path, "\"coefficients\" must be an array of arrays");
  std::vector<double> coefficients;
  coefficients.reserve(rows.size() * static_cast<std::size_t>(dimension));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string name = "\"coefficients\"[" + std::to_string(i) + "]";
    const std::vector<double> row = numbers(rows[i], name, path);
    if (row.size() != static_cast<std::size_t>(dimension)) {
      throw json_error(path, name + " has " + std::to_string(row.size()) + " components, \"dimension\" is " +
                                 std::to_string(dimension));
    }
    coefficients.insert(coefficients.end(), row.begin(), row.end());
  }
  try {
    Boundary boundary = parse_boundary(boundary_text.get<std::string>());
    if ((boundary.kind == Boundary::Kind::periodic) != periodic.get<bool>()) {
      throw json_error(path, "\"periodic\" disagrees with \"boundary\" " + boundary_text.dump());
    }
    Spline spline(degree, static_cast<std::size_t>(dimension), std::move(knots), std::move(coefficients),
                  std::move(boundary));
    const std::vector<double> domain = numbers(member(document, "domain", path), "\"domain\"", path);
    if (domain.size() != 2 || domain[0] != spline.domain_begin() || domain[1] != spline.domain_end()) {
      throw json_error(
          path, "\"domain\" " + member(document, "domain", path).dump() + " is not [knot n, knot m+n] of the knots");
    }
    return spline;
  } catch (const Error& e) {
    if (std::string_view(e.what()).starts_with(path + ":")) throw;
    throw Error(ErrorKind::data, path + ": " + e.what());
  }
}

}  // namespace bspline::cli
