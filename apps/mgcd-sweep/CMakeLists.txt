# mgcd-sweep: a Python (>= 3.11) script that runs a list of mgcd-pack scenarios and plots them.
# Installed beside mgcd-pack, which it finds there.
install(PROGRAMS mgcd-sweep.py DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME mgcd-sweep)
# Its settling evidence, landed results, plots, status report and TOML writer: modules it
# imports from its own folder; and sweep_dt.py, phi against the time step across sweeps' CSVs.
install(FILES sweep_evidence.py sweep_landed.py sweep_plots.py sweep_status.py sweep_toml.py
  DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS sweep_dt.py
  DESTINATION ${CMAKE_INSTALL_BINDIR})
