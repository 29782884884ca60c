#include "msp/io/cut_file.h"

#include <nlohmann/json.hpp>

#include <cctype>
#include <fstream>
#include <sstream>

#include "msp/core/errors.h"

namespace msp {

namespace {

CutFile from_json(const std::string& path, const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw IOError(path + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("cut_loops") || !j["cut_loops"].is_array())
    throw IOError(path + ": JSON without a \"cut_loops\" array");
  CutFile file;
  for (std::size_t k = 0; k < j["cut_loops"].size(); ++k) {
    const nlohmann::json& item = j["cut_loops"][k];
    std::string kind;
    if (item.is_object() && item.contains("kind") && item["kind"].is_string()) kind = item["kind"].get<std::string>();
    if (!kind.empty() && kind != "handle" && kind != "boundary")
      throw IOError(path + ": cut_loops[" + std::to_string(k) + "] has kind '" + kind + "' (handle or boundary)");
    file.kinds.push_back(kind);
    const nlohmann::json& vertices = item.is_object() && item.contains("vertices") ? item["vertices"] : item;
    if (!vertices.is_array()) throw IOError(path + ": cut_loops[" + std::to_string(k) + "] is not a list of vertices");
    std::vector<int> loop;
    for (const nlohmann::json& v : vertices) {
      if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > 2147483647LL)
        throw IOError(path + ": cut_loops[" + std::to_string(k) + "] holds " + v.dump() +
                      ", not a vertex index");
      loop.push_back(v.get<int>());
    }
    file.loops.push_back(std::move(loop));
  }
  return file;
}

CutFile from_text(const std::string& path, const std::string& text) {
  CutFile file;
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const std::size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    for (char& c : line)
      if (c == ',') c = ' ';
    std::istringstream tokens(line);
    std::vector<int> loop;
    std::string kind;
    for (std::string token; tokens >> token;) {
      if (loop.empty() && kind.empty() && (token == "handle" || token == "boundary")) {
        kind = token;
        continue;
      }
      bool digits = !token.empty() && token.size() <= 9;
      for (char c : token) digits = digits && std::isdigit(static_cast<unsigned char>(c));
      if (!digits) throw IOError(path + ":" + std::to_string(number) + ": '" + token + "' is not a vertex index");
      loop.push_back(std::stoi(token));
    }
    if (!loop.empty()) {
      file.loops.push_back(std::move(loop));
      file.kinds.push_back(kind);
    }
  }
  return file;
}

}  // namespace

CutFile read_cut_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IOError(path + ": cannot open the cut-graph file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::size_t first = 0;
  while (first < text.size() && std::isspace(static_cast<unsigned char>(text[first]))) ++first;
  CutFile file = first < text.size() && text[first] == '{' ? from_json(path, text) : from_text(path, text);
  if (file.loops.empty()) throw IOError(path + ": no cut loop in the file");
  return file;
}

}  // namespace msp
