#include "dem/force_contributors.hpp"

#include <algorithm>
#include <chrono>

#include "core/error.hpp"

namespace flexmem::dem {

ForceRegistration::ForceRegistration(ForceRegistration&& other) noexcept
    : registry_(std::move(other.registry_)), id_(other.id_) {
  other.registry_.reset();
  other.id_ = 0;
}

ForceRegistration& ForceRegistration::operator=(ForceRegistration&& other) noexcept {
  if (this != &other) {
    reset();
    registry_ = std::move(other.registry_);
    id_ = other.id_;
    other.registry_.reset();
    other.id_ = 0;
  }
  return *this;
}

void ForceRegistration::reset() noexcept {
  if (const std::shared_ptr<ForceContributors> r = registry_.lock()) r->remove(id_);
  registry_.reset();
  id_ = 0;
}

bool ForceRegistration::active() const {
  const std::shared_ptr<ForceContributors> r = registry_.lock();
  return r && r->contains(id_);
}

ForceRegistration ForceContributors::add(std::string name, ForceContributor contributor, int order,
                                         ContributorStiffness stiffness, ContributorDashpots dashpots) {
  if (name.empty()) throw Error("force contributor: the name must not be empty");
  if (!contributor) throw Error("force contributor '" + name + "': the function is empty");
  if (static_cast<bool>(dashpots.links) != static_cast<bool>(dashpots.correct))
    throw Error("force contributor '" + name + "': its dashpots need both functions (links and correct)");
  if (calling_) throw Error("force contributor '" + name + "': cannot register from inside a contributor");
  for (const Entry& e : entries_)
    if (e.name == name) throw Error("force contributor '" + name + "' is already registered");
  if (weak_from_this().expired()) throw Error("force contributors: the registry must be held by a std::shared_ptr");
  const std::uint64_t id = next_id_++;
  // After every entry of a lower or equal order: equal orders keep registration order.
  const auto at =
      std::upper_bound(entries_.begin(), entries_.end(), order, [](int o, const Entry& e) { return o < e.order; });
  entries_.insert(at, Entry{std::move(name), order, id, std::move(contributor), std::move(stiffness), std::move(dashpots), false});
  return ForceRegistration(weak_from_this(), id);
}

void ForceContributors::call(Particles& p, double time, bool timed) {
  struct Done {  // also when a contributor throws: leave the call and drop removed entries
    ForceContributors& r;
    ~Done() {
      r.calling_ = false;
      if (!r.removed_while_calling_) return;
      r.removed_while_calling_ = false;
      std::erase_if(r.entries_, [](const Entry& e) { return e.removed; });
    }
  } done{*this};
  calling_ = true;
  using Clock = std::chrono::steady_clock;
  for (std::size_t k = 0; k < entries_.size(); ++k) {
    if (entries_[k].removed) continue;
    const Clock::time_point start = timed ? Clock::now() : Clock::time_point{};
    entries_[k].contributor(p, time);
    if (timed) entries_[k].seconds += std::chrono::duration<double>(Clock::now() - start).count();
  }
}

std::vector<std::pair<std::string, double>> ForceContributors::timing() const {
  std::vector<std::pair<std::string, double>> out;
  for (const Entry& e : entries_)
    if (!e.removed) out.emplace_back(e.name, e.seconds);
  return out;
}

void ForceContributors::reset_timing() {
  for (Entry& e : entries_) e.seconds = 0.0;
}

void ForceContributors::add_stiffness(const Particles& p, std::vector<double>& stiffness) const {
  for (const Entry& e : entries_)
    if (!e.removed && e.stiffness) e.stiffness(p, stiffness);
}

bool ForceContributors::any_stiffness() const {
  return std::any_of(entries_.begin(), entries_.end(), [](const Entry& e) { return !e.removed && e.stiffness; });
}

void ForceContributors::dashpots(std::vector<const ContributorDashpots*>& out) const {
  out.clear();
  for (const Entry& e : entries_)
    if (!e.removed && e.dashpots) out.push_back(&e.dashpots);
}

std::vector<std::string> ForceContributors::names() const {
  std::vector<std::string> out;
  for (const Entry& e : entries_)
    if (!e.removed) out.push_back(e.name);
  return out;
}

bool ForceContributors::contains(std::uint64_t id) const {
  return std::any_of(entries_.begin(), entries_.end(), [id](const Entry& e) { return e.id == id && !e.removed; });
}

void ForceContributors::remove(std::uint64_t id) noexcept {
  const auto it = std::find_if(entries_.begin(), entries_.end(), [id](const Entry& e) { return e.id == id; });
  if (it == entries_.end()) return;
  if (calling_) {  // call() is iterating (maybe inside this very contributor): erase afterwards
    it->removed = true;
    removed_while_calling_ = true;
  } else {
    entries_.erase(it);
  }
}

}  // namespace flexmem::dem
