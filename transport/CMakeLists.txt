# transport: participants and profiles, typed topics, request/reply, IDL <-> planner conversions.
# The only module (with apps and hardware) that sees a DDS header.
dockplan_module(transport
  DEPENDS
    dockplan::planner
    dockplan::idl
    fastrtps
    fastcdr
    Threads::Threads
  PRIVATE_DEPENDS
    OpenSSL::Crypto)
