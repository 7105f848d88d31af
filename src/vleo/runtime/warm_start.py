"""Imported first by every workflow adapter: runs the job in the workflow's warm process when there is one
(vleo.runtime.warm_process, docs/speed.md), else does nothing and the adapter runs in its own process."""

from vleo.runtime.warm_process import delegate

delegate()
