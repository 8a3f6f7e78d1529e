// A name -> factory registry for plugins (cameras, bokehs, integrators, materials, commands...).
// Each plugin file defines one static Registration, so adding a plugin touches no other file
// (Mitsuba 3's plugin manager, without dynamic loading).
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace sweep {

template <class Interface, class... Args>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Interface>(Args...)>;

  static Registry& instance() {
    static Registry r;
    return r;
  }
  void add(const std::string& name, Factory f) { factories_[name] = std::move(f); }
  const Factory* find(const std::string& name) const {
    auto it = factories_.find(name);
    return it == factories_.end() ? nullptr : &it->second;
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (auto& [k, v] : factories_) out.push_back(k);
    return out;
  }
  // "a, b, c" for error messages.
  std::string joined_names() const {
    std::string out;
    for (auto& [k, v] : factories_) out += (out.empty() ? "" : ", ") + k;
    return out;
  }

  struct Registration {
    Registration(const std::string& name, Factory f) { Registry::instance().add(name, std::move(f)); }
  };

 private:
  std::map<std::string, Factory> factories_;
};

}  // namespace sweep
