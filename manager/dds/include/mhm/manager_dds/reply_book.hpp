#pragma once
// The answers the manager gave, by the request's identity (its client's name
// and sequence number). A client that heard no answer in time (the manager
// was restarting, or the reply was lost) sends the same request again; it is
// the same request, answered as before and never served twice. With a store
// the answers are kept in the same transaction as the request's effect
// (store::GivenReply), so a restarted manager knows them too. Bounded: the
// oldest answers go first (a client sends again within seconds).

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>

#include "mhm/store/store.hpp"
#include "mhm/wire/types.hpp"

namespace mhm::manager_dds {

class ReplyBook {
 public:
  explicit ReplyBook(std::size_t capacity = store::StoreOptions{}.replies) : capacity_(capacity) {}

  // The answer given to `client`'s request `seq`, or nullptr: not seen yet.
  const wire::UserReply* find(const std::string& client, std::uint64_t seq) const;
  void add(const wire::UserReply& reply);
  std::size_t size() const { return by_key_.size(); }

 private:
  using Key = std::pair<std::string, std::uint64_t>;
  std::size_t capacity_;
  std::map<Key, wire::UserReply> by_key_;
  std::deque<Key> order_;  // oldest first
};

store::GivenReply to_given(const wire::UserReply& reply);
wire::UserReply from_given(const store::GivenReply& given);

}  // namespace mhm::manager_dds
