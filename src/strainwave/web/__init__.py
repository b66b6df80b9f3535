"""The browser designer behind ``strainwave serve``: a local Starlette application.

:mod:`~strainwave.web.schema` describes the design file's keys for the form,
:mod:`~strainwave.web.service` validates, evaluates and writes designs (no web framework),
:mod:`~strainwave.web.plotdata` thins an evaluation into the live plots' data,
:mod:`~strainwave.web.jobs` runs optimisations in their own processes and
:mod:`~strainwave.web.app` is the application; ``static/`` holds the page: index.html, style.css and vanilla JS (plot.js the SVG
charts, app.js state, live evaluation and actions, form.js the form, views.js the tables and plots).
Starlette and uvicorn are imported only by the application and the ``serve`` command.
"""
