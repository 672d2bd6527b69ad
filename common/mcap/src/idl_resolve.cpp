#include "roamer/mcap/idl_resolve.h"

#include <fstream>
#include <set>
#include <sstream>
#include <vector>

namespace roamer::mcap {
namespace {

struct Resolver {
  const IdlLoader& load;
  std::set<std::string> done;
  std::vector<std::string> stack;
  std::string out;
  std::string error;

  bool Add(const std::string& name, const std::string& includer) {
    for (const auto& s : stack)
      if (s == name) {
        error = "IDL include cycle: " + includer + " includes " + name + ", which is open";
        return false;
      }
    if (done.count(name)) return true;
    const std::optional<std::string> text = load(name);
    if (!text) {
      error = includer.empty() ? "IDL file '" + name + "' not found"
                               : "IDL file '" + name + "' (included by " + includer + ") not found";
      return false;
    }
    stack.push_back(name);
    std::istringstream lines(*text);
    std::string line;
    int line_no = 0;
    while (std::getline(lines, line)) {
      ++line_no;
      const size_t first = line.find_first_not_of(" \t");
      if (first != std::string::npos && line.compare(first, 8, "#include") == 0) {
        const size_t open = line.find_first_of("\"<", first + 8);
        const char close_char = (open != std::string::npos && line[open] == '<') ? '>' : '"';
        const size_t close =
            open == std::string::npos ? std::string::npos : line.find(close_char, open + 1);
        if (close == std::string::npos || close == open + 1) {
          error = name + ":" + std::to_string(line_no) + ": malformed #include";
          return false;
        }
        if (!Add(line.substr(open + 1, close - open - 1), name)) return false;
        continue;
      }
      out += line;
      out += '\n';
    }
    stack.pop_back();
    done.insert(name);
    return true;
  }
};

}  // namespace

Result<std::string> ResolveIdlIncludes(const std::string& root, const IdlLoader& load) {
  Resolver r{load, {}, {}, {}, {}};
  if (!r.Add(root, "")) return Result<std::string>::Error(r.error);
  return Result<std::string>::Ok(std::move(r.out));
}

IdlLoader DirectoryIdlLoader(const std::string& dir) {
  return [dir](const std::string& name) -> std::optional<std::string> {
    std::ifstream f(dir + "/" + name, std::ios::binary);
    if (!f) return std::nullopt;
    std::ostringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
}

}  // namespace roamer::mcap
