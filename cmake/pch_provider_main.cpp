// The one translation unit of a precompiled-header provider executable (cmake/RoamerHelpers.cmake:
// roamer_pch_providers): the target exists for its precompiled header, which the other
// executables of its kind reuse. (No macro may mark it: a PCH is only used by TUs that define
// every macro it was made with.)
int main() { return 0; }
