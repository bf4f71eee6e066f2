"""The scenarios of run_services.py, one module per kind, each a function
of a service_run.Run."""
