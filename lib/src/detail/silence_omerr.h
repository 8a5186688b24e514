#pragma once
// OpenMesh reports every face that `add_face` refuses on its process-wide omerr stream;
// lapdeform reports them as one notice or an exception instead. The guard restores the previous
// state, so a caller's own disable() survives. Not thread-safe: omerr is global.

#include <OpenMesh/Core/System/omstream.hh>

namespace lapdeform::detail {

class SilenceOmerr
{
  public:
    SilenceOmerr() : enabled_(::omerr().is_enabled()) { ::omerr().disable(); }
    ~SilenceOmerr()
    {
        if (enabled_)
            ::omerr().enable();
    }
    SilenceOmerr(const SilenceOmerr&) = delete;
    SilenceOmerr& operator=(const SilenceOmerr&) = delete;

  private:
    bool enabled_;
};

}  // namespace lapdeform::detail
