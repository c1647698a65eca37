// ObjectClaim: the objects some thread is inside a call on, under one mutex. The list holds at
// most one entry per running thread, so a linear search is the fast way; it allocates only
// when it first grows past that count.
#include "gil.hpp"

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <vector>

namespace dynbal_bindings {
namespace {
struct Claims {
  std::mutex mutex;
  std::condition_variable released;
  std::vector<const void*> objects;
};
Claims& claims() {
  static Claims* c = new Claims;  // never destroyed: threads may still release claims at exit
  return *c;
}
}  // namespace

ObjectClaim::ObjectClaim(const void* object) : object_(object) {
  Claims& c = claims();
  std::unique_lock<std::mutex> lock(c.mutex);
  c.released.wait(lock, [&] { return std::find(c.objects.begin(), c.objects.end(), object) == c.objects.end(); });
  c.objects.push_back(object);
}

ObjectClaim::~ObjectClaim() {
  Claims& c = claims();
  {
    const std::lock_guard<std::mutex> lock(c.mutex);
    c.objects.erase(std::find(c.objects.begin(), c.objects.end(), object_));
  }
  c.released.notify_all();
}

}  // namespace dynbal_bindings
