"""Infrastructure: where bytes are kept and what is recorded about the jobs that made them.

Nothing here computes a result. That is the package rule the code fingerprint applies
(`arcbench.infra.fingerprint`): a change to a module of this package never reruns a job, so a
module that can change an artifact's bytes does not belong here.
"""
