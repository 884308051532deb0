#include "mhm/manager_dds/reply_book.hpp"

namespace mhm::manager_dds {

const wire::UserReply* ReplyBook::find(const std::string& client, std::uint64_t seq) const {
  const auto it = by_key_.find({client, seq});
  return it == by_key_.end() ? nullptr : &it->second;
}

void ReplyBook::add(const wire::UserReply& reply) {
  Key key{reply.client().to_string(), reply.seq()};
  if (by_key_.insert_or_assign(key, reply).second) order_.push_back(std::move(key));
  while (order_.size() > capacity_) {
    by_key_.erase(order_.front());
    order_.pop_front();
  }
}

store::GivenReply to_given(const wire::UserReply& r) {
  return {r.client().to_string(), r.seq(), r.ok(), r.code(), r.reason().to_string(), r.request_id(),
          r.text().to_string()};
}

wire::UserReply from_given(const store::GivenReply& g) {
  wire::UserReply r;
  r.client(g.client);
  r.seq(g.seq);
  r.ok(g.ok);
  r.code(static_cast<std::uint8_t>(g.code));
  r.reason(g.reason);
  r.request_id(g.request_id);
  r.text(g.text);
  return r;
}

}  // namespace mhm::manager_dds
