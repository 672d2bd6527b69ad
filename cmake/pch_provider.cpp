// The one translation unit of a precompiled-header provider library (cmake/RoamerHelpers.cmake:
// roamer_pch_providers): the target exists for its precompiled header, which the other static
// libraries reuse.
