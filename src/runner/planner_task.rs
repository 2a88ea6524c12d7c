//! MPPI as a stage of the loop: a state in, a command out.

use super::pipeline::Task;
use super::recovery::{Recovery, RecoveryChange};
use msgs::Control;
use stack::cost::MapView;
use stack::{GaussianSampler, ModelState, Mppi, MppiPreview, MppiStats, PaperCost, PlanningModel};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The controller the loop runs.
pub type Controller = Mppi<PlanningModel, PaperCost, GaussianSampler>;

/// One optimisation: the state to plan from and, in direct mode, a new egocentric map to plan on
/// from now on.
pub struct PlanJob {
    /// When the state was read (the command's age counts from here).
    pub stamp: msgs::SimTime,
    /// When the command takes effect: the time the state was carried forward to, where the plan
    /// starts.
    pub effect: msgs::SimTime,
    /// The state (already carried forward to when the command takes effect, when asked).
    pub state: ModelState,
    /// A local map in the car's frame that replaces the cost's map before this optimisation.
    pub direct_map: Option<tracks::GlobalCostMap>,
}

/// The command and what the optimisation saw.
pub struct PlanOutput {
    /// The job's stamp.
    pub stamp: msgs::SimTime,
    /// Where the plan starts (the job's `effect`).
    pub effect: msgs::SimTime,
    /// The plan with its feedback gains, when the controller tracks it between optimisations.
    pub tracking: Option<stack::TrackingPlan>,
    /// The command.
    pub control: Control,
    /// The optimiser's figures.
    pub stats: MppiStats,
    /// Wall time of the optimisation (measured only).
    pub wall: Duration,
    /// The plan's and some rollouts' paths, every [`PlannerTask::with_previews`]-th
    /// optimisation.
    pub preview: Option<MppiPreview>,
    /// A recovery from a standstill that started or ended with this optimisation.
    pub recovery: Option<RecoveryChange>,
}

/// MPPI with the thread pool its rollouts run on.
pub struct PlannerTask {
    mppi: Controller,
    pool: Arc<rayon::ThreadPool>,
    previews: Option<Previews>,
    feedback: Option<stack::FeedbackConfig>,
    recovery: Option<Recovery>,
    optimisations: u64,
}

/// Which optimisations hand back their paths, and how many rollouts.
#[derive(Debug, Clone, Copy)]
struct Previews {
    every: u64,
    rollouts: usize,
}

impl PlannerTask {
    /// The controller, its rollouts on `pool`.
    pub fn new(mppi: Controller, pool: Arc<rayon::ThreadPool>) -> Self {
        PlannerTask {
            mppi,
            pool,
            previews: None,
            feedback: None,
            recovery: None,
            optimisations: 0,
        }
    }

    /// Hands back the plan with time-varying LQR gains along it after every optimisation, for
    /// the loop to track between optimisations ([`stack::tracking`]).
    pub fn with_feedback(mut self, cfg: stack::FeedbackConfig) -> Self {
        self.feedback = Some(cfg);
        self
    }

    /// Recovers from standstills across the track with `recovery` ([`super::recovery`]).
    pub fn with_recovery(mut self, recovery: Recovery) -> Self {
        self.recovery = Some(recovery);
        self
    }

    /// Hands back the paths of the plan and of `rollouts` samples every `every`-th
    /// optimisation (a recording draws them; the first optimisation is one of them).
    pub fn with_previews(mut self, every: u64, rollouts: usize) -> Self {
        self.previews = Some(Previews {
            every: every.max(1),
            rollouts,
        });
        self
    }
}

impl Task for PlannerTask {
    type Job = PlanJob;
    type Output = PlanOutput;

    fn run(&mut self, job: PlanJob) -> PlanOutput {
        if let Some(map) = &job.direct_map {
            self.mppi.cost_mut().set_map(MapView::new(map));
        }
        let recovery = self.recovery.as_mut().and_then(|r| {
            let (objective, change) = r.update(job.effect, &job.state);
            self.mppi.cost_mut().set_align(objective);
            change
        });
        let t0 = Instant::now();
        let mppi = &mut self.mppi;
        let (u, stats) = self.pool.install(|| mppi.compute(&job.state));
        let tracking = self
            .feedback
            .as_ref()
            .and_then(|cfg| self.mppi.tracking_plan(cfg));
        let wall = t0.elapsed();
        let preview = self
            .previews
            .filter(|p| self.optimisations.is_multiple_of(p.every))
            .map(|p| self.mppi.preview(p.rollouts, 4));
        self.optimisations += 1;
        PlanOutput {
            stamp: job.stamp,
            effect: job.effect,
            tracking,
            control: Control {
                steering: u.steering as f64,
                throttle: u.throttle as f64,
            },
            stats,
            wall,
            preview,
            recovery,
        }
    }
}
