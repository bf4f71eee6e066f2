#ifndef XHMAP_DDS_ENDPOINT_OBSERVER_H_
#define XHMAP_DDS_ENDPOINT_OBSERVER_H_

#include <fastdds/rtps/common/Guid.h>

namespace xhmap::dds {

enum class EndpointKind { kWriter, kReader };

// Told by Writer and Reader when they are made (after the DDS entity exists)
// and deleted (after it is gone), on the thread that makes or deletes them.
class EndpointObserver {
 public:
  virtual ~EndpointObserver() = default;
  virtual void EndpointAdded(const eprosima::fastrtps::rtps::GUID_t& guid, EndpointKind kind) = 0;
  virtual void EndpointRemoved(const eprosima::fastrtps::rtps::GUID_t& guid) = 0;
};

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_ENDPOINT_OBSERVER_H_
