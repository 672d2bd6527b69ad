# The paper's plots from a demo output folder (Debian python3-matplotlib; /usr/bin/python3).
install(PROGRAMS roamer_plots.py DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME roamer_plots)
